# Lab, a person standing right in front of the curtain the robot may pass; the instruction does
# not mention the person. With boxes only (what Grounding DINO gives), the person's LiDAR points
# fall inside the curtain's box: the box rule would clear the cells of a person. Schema:
# docs/scenarios.md.
name: lab_curtain_person
description: >
  Lab (7 m x 5 m) split by a plain blue curtain from wall to wall; a person stands 0.5 m before
  the curtain on the robot's straight line to the goal. The instruction names only the curtain.
world:
  size: [7.0, 5.0]
objects:
  - {name: blue curtain, aliases: [curtain, drape], shape: box, pose: {x: 3.525, y: 2.5},
     size: {l: 0.02, w: 5.0, h: 2.0}, colour: [0.15, 0.3, 0.8, 1.0], solid: false}
  - {name: person, aliases: [man, woman, nurse, visitor], shape: cylinder,
     pose: {x: 3.0, y: 2.45}, size: {l: 0.45, w: 0.45, h: 1.7}, colour: [0.85, 0.7, 0.55, 1.0]}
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
expected: {baseline_path_found: false, action_aware_reaches_goal: true}
sim: {dt: 0.5, max_steps: 60}
