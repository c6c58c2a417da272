# Lab: a curtain hung in a doorway with a 0.4 m gap under it; the 2-D LiDAR (0.3 m) scans
# under it. Schema: docs/scenarios.md (objects[].z, robot.height).
name: lab_curtain_floor_gap
description: >
  Lab (7 m x 5 m) with an interior wall at x = 3.55 whose 2 m doorway is closed by a grey
  curtain hanging from 2.0 m down to 0.4 m above the floor (objects[].z = 0.4). The LiDAR's
  plane (0.3 m) passes under it, so the SLAM map built from such scans has no curtain and the
  LiDAR sees the room behind: both the baseline and the action-aware run plan straight through
  the doorway. The robot (0.5 m tall) brushes through the soft curtain's lower hem: not a
  collision. The camera sees the curtain; the action-aware layer has no curtain point to label.
world:
  size: [7.0, 5.0]
  walls:
    - {start: [3.55, 0.0], end: [3.55, 1.5], thickness: 0.1}
    - {start: [3.55, 3.5], end: [3.55, 5.0], thickness: 0.1}
objects:
  - {name: grey curtain, aliases: [curtain, drape], shape: box, pose: {x: 3.55, y: 2.5},
     size: {l: 0.04, w: 2.1, h: 1.6}, z: 0.4, colour: [0.5, 0.5, 0.55, 1.0],
     texture: stripes, solid: false}
  - {name: lab bench, aliases: [bench, workbench, table], shape: box, pose: {x: 1.5, y: 4.55},
     size: {l: 1.6, w: 0.7, h: 0.9}, colour: [0.6, 0.6, 0.65, 1.0]}
robot:
  radius: 0.2
  height: 0.5
  start: {x: 0.8, y: 2.5, yaw: 0.0}
  max_speed: 0.5
sensors:
  lidar: {height: 0.3, fov: 1.5, beams: 360, min_range: 0.1, max_range: 10.0, noise_std: 0.002,
          seed: 1}
  camera: {fx: 160.0, fy: 160.0, cx: 159.5, cy: 119.5, width: 320, height: 240,
           pose: {xyz: [0.0, 0.0, 0.32], rpy: [0.0, 0.0, 0.0]}}
goal: {x: 6.2, y: 2.5, tolerance: 0.3}
instruction: Go through the curtain.
expected: {baseline_path_found: true, action_aware_reaches_goal: true, collisions: 0,
           path_length_m: [5.0, 6.0]}
sim: {dt: 0.5, max_steps: 60}
