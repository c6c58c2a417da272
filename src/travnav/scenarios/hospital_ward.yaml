# The paper's Gazebo scenario: a hospital ward split by an orange wooden wall that the
# instruction declares traversable. Schema: docs/scenarios.md. Metres and radians (REP-103).
name: hospital_ward
description: >
  Hospital ward (8 m x 6 m) divided by an orange wooden wall (soft: the robot may push through
  it). Elder lady patient, medical instrument, walker, freezer condenser, cabinet and a white
  table are solid.
world:
  size: [8.0, 6.0]
objects:
  - {name: orange wooden wall, aliases: [wooden wall, wooden partition, partition], shape: box,
     pose: {x: 4.025, y: 3.0}, size: {l: 0.02, w: 6.0, h: 1.8}, colour: [0.95, 0.5, 0.1, 1.0],
     texture: stripes, solid: false}
  - {name: elder lady patient, aliases: [patient, elderly lady, old lady, lady, person],
     shape: cylinder, pose: {x: 1.2, y: 5.1}, size: {l: 0.5, h: 1.3}, colour: [0.9, 0.7, 0.7, 1.0]}
  - {name: medical instrument, aliases: [instrument, medical device, monitor], shape: box,
     pose: {x: 2.6, y: 5.4}, size: {l: 0.5, w: 0.4, h: 1.1}, colour: [0.3, 0.5, 0.7, 1.0]}
  - {name: walker, aliases: [walking frame, zimmer frame], shape: box,
     pose: {x: 2.8, y: 0.8}, size: {l: 0.5, w: 0.5, h: 0.8}, colour: [0.5, 0.5, 0.55, 1.0]}
  - {name: freezer condenser, aliases: [condenser, freezer], shape: box,
     pose: {x: 6.9, y: 5.3}, size: {l: 0.8, w: 0.6, h: 1.2}, colour: [0.7, 0.75, 0.8, 1.0]}
  - {name: cabinet, aliases: [cupboard], shape: box, pose: {x: 7.5, y: 1.0},
     size: {l: 0.5, w: 1.0, h: 1.5}, colour: [0.55, 0.35, 0.2, 1.0], texture: noise}
  - {name: white table, aliases: [table, desk], shape: box, pose: {x: 5.8, y: 1.3},
     size: {l: 1.0, w: 0.6, h: 0.75}, colour: [0.97, 0.97, 0.97, 1.0]}
map: {resolution: 0.05}
robot:
  radius: 0.2
  start: {x: 1.0, y: 3.0, yaw: 0.0}
  max_speed: 0.5
sensors:
  lidar: {height: 0.3, fov: 1.5, beams: 360, min_range: 0.1, max_range: 10.0, noise_std: 0.002,
          seed: 1}
  camera: {fx: 160.0, fy: 160.0, cx: 159.5, cy: 119.5, width: 320, height: 240,
           pose: {xyz: [0.0, 0.0, 0.32], rpy: [0.0, 0.0, 0.0]}}
goal: {x: 6.8, y: 3.2, tolerance: 0.3}
instruction: Go through the orange wooden wall
expected: {baseline_path_found: false, action_aware_reaches_goal: true}
sim: {dt: 0.5, max_steps: 60}
