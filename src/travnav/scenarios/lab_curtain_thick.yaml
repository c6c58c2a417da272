# Lab, a real curtain: 8 cm deep, hung askew (0.15 rad) and 2.5 cm off the map's cell grid, in
# a doorway. The SLAM map marks its whole depth occupied; the LiDAR sees only its front face.
# Schema: docs/scenarios.md.
name: lab_curtain_thick
description: >
  Lab (7 m x 5 m) with an interior wall at x = 3.55 whose 2 m doorway is closed by a heavy
  curtain 8 cm deep, hung askew and off the map's cell grid. Only the costmap's
  traversable_depth_m (0.3 m by default) lets the robot through: clearing only the cells the
  beams hit leaves the mapped depth behind them lethal.
world:
  size: [7.0, 5.0]
  walls:
    - {start: [3.55, 0.0], end: [3.55, 1.5], thickness: 0.1}
    - {start: [3.55, 3.5], end: [3.55, 5.0], thickness: 0.1}
objects:
  - {name: grey curtain, aliases: [curtain, drape], shape: box, pose: {x: 3.55, y: 2.5, yaw: 0.15},
     size: {l: 0.08, w: 2.1, h: 2.0}, colour: [0.5, 0.5, 0.55, 1.0], texture: stripes,
     solid: false}
  - {name: lab bench, aliases: [bench, workbench, table], shape: box, pose: {x: 1.5, y: 4.55},
     size: {l: 1.6, w: 0.7, h: 0.9}, colour: [0.6, 0.6, 0.65, 1.0]}
robot:
  radius: 0.2
  start: {x: 0.8, y: 2.5, yaw: 0.0}
  max_speed: 0.5
sensors:
  lidar: {height: 0.3, fov: 1.5, beams: 360, min_range: 0.1, max_range: 10.0, noise_std: 0.002,
          seed: 1}
  camera: {fx: 160.0, fy: 160.0, cx: 159.5, cy: 119.5, width: 320, height: 240,
           pose: {xyz: [0.0, 0.0, 0.32], rpy: [0.0, 0.0, 0.0]}}
goal: {x: 6.2, y: 2.5, tolerance: 0.3}
instruction: Go through the curtain.
expected: {baseline_path_found: false, action_aware_reaches_goal: true, collisions: 0,
           path_length_m: [5.0, 7.5]}
sim: {dt: 0.5, max_steps: 60}
