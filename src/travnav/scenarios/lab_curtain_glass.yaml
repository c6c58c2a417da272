# Lab, the case a 2D map cannot tell apart: a glass panel hung right behind part of a curtain.
# The SLAM map shows curtain and glass as one thick occupied band, so clearing the curtain's
# mapped depth also clears the glass; the LiDAR cannot see it behind the curtain. The robot
# finds it with its bumper: the contact layer marks it, the robot backs off, replans through
# another part of the curtain, and reaches the goal with one collision. Schema: docs/scenarios.md.
name: lab_curtain_glass
description: >
  Lab (7 m x 5 m) split by a plain blue curtain from wall to wall; directly behind its middle
  2 m hangs a glass panel (solid). One bump is the expected price of a 2D map; the contact
  layer keeps the panel lethal for the rest of the run.
world:
  size: [7.0, 5.0]
objects:
  - {name: blue curtain, aliases: [curtain, drape], shape: box, pose: {x: 3.525, y: 2.5},
     size: {l: 0.02, w: 5.0, h: 2.0}, colour: [0.15, 0.3, 0.8, 1.0], solid: false}
  - {name: glass panel, aliases: [glass, panel, window], shape: box, pose: {x: 3.56, y: 2.5},
     size: {l: 0.02, w: 2.0, h: 2.0}, colour: [0.8, 0.9, 0.95, 1.0]}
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
expected: {baseline_path_found: false, action_aware_reaches_goal: true, collisions: 1}
sim: {dt: 0.5, max_steps: 80}
