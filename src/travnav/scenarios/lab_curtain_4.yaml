# Lab, curtain 4 of 4: a green mottled curtain hung across the room's length (along x).
name: lab_curtain_4
description: >
  Lab (7 m x 5 m) split along its length by a green mottled curtain at y = 2.525; the robot
  starts on the lower side and the goal is on the upper side, with a chair in between.
world:
  size: [7.0, 5.0]
objects:
  - {name: green curtain, aliases: [curtain, drape], shape: box, pose: {x: 3.5, y: 2.525},
     size: {l: 7.0, w: 0.02, h: 2.0}, colour: [0.2, 0.6, 0.3, 1.0], texture: noise,
     solid: false}
  - {name: chair, aliases: [office chair, seat], shape: box, pose: {x: 3.3, y: 1.8, yaw: 0.5},
     size: {l: 0.5, w: 0.5, h: 0.9}, colour: [0.15, 0.15, 0.2, 1.0]}
  - {name: lab bench, aliases: [bench, workbench, table], shape: box, pose: {x: 0.9, y: 4.55},
     size: {l: 1.6, w: 0.7, h: 0.9}, colour: [0.6, 0.6, 0.65, 1.0]}
  - {name: shelf, aliases: [bookshelf, rack], shape: box, pose: {x: 6.5, y: 1.0},
     size: {l: 0.4, w: 1.0, h: 1.8}, colour: [0.45, 0.3, 0.2, 1.0], texture: noise}
robot:
  radius: 0.2
  start: {x: 3.5, y: 0.6, yaw: 1.5707963}
  max_speed: 0.5
sensors:
  lidar: {height: 0.3, fov: 1.5, beams: 360, min_range: 0.1, max_range: 10.0, noise_std: 0.002,
          seed: 1}
  camera: {fx: 160.0, fy: 160.0, cx: 159.5, cy: 119.5, width: 320, height: 240,
           pose: {xyz: [0.0, 0.0, 0.32], rpy: [0.0, 0.0, 0.0]}}
goal: {x: 3.6, y: 4.3, tolerance: 0.3}
instruction: Go through the curtain and watch out the chair.
expected: {baseline_path_found: false, action_aware_reaches_goal: true}
sim: {dt: 0.5, max_steps: 60}
