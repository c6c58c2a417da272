# A long lab whose curtain hangs 7 m from the start, beyond the costmap's 5 m obstacle range:
# at the start the robot cannot judge it. Without exploration it looks around and gives up;
# with it, it drives towards what the SLAM map shows (the curtain's band) until its sensors
# reach the curtain, then passes it. Schema: docs/scenarios.md.
name: lab_far_curtain
description: >
  Lab (12 m x 4 m) split by a plain blue curtain from wall to wall at x = 8; the robot starts
  7.2 m before it. The instruction names the curtain.
world:
  size: [12.0, 4.0]
objects:
  - {name: blue curtain, aliases: [curtain, drape], shape: box, pose: {x: 8.025, y: 2.0},
     size: {l: 0.02, w: 4.0, h: 2.0}, colour: [0.15, 0.3, 0.8, 1.0], solid: false}
  - {name: lab bench, aliases: [bench, workbench, table], shape: box, pose: {x: 4.0, y: 3.55},
     size: {l: 1.6, w: 0.7, h: 0.9}, colour: [0.6, 0.6, 0.65, 1.0]}
robot:
  radius: 0.2
  start: {x: 0.8, y: 2.0, yaw: 0.0}
  max_speed: 0.5
sensors:
  lidar: {height: 0.3, fov: 1.5, beams: 360, min_range: 0.1, max_range: 10.0, noise_std: 0.002,
          seed: 1}
  camera: {fx: 160.0, fy: 160.0, cx: 159.5, cy: 119.5, width: 320, height: 240,
           pose: {xyz: [0.0, 0.0, 0.32], rpy: [0.0, 0.0, 0.0]}}
goal: {x: 11.2, y: 2.0, tolerance: 0.3}
instruction: Go through the curtain.
expected: {baseline_path_found: false, action_aware_reaches_goal: true}
sim: {dt: 0.5, max_steps: 90}
