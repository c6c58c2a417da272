# Medical room (MRC): a hospital bed, a medical trolley, a privacy curtain to pass and a
# warning sign to keep clear of; the person who asked for the medicine waits behind the curtain.
name: mrc_medical
description: >
  Medical room (8 m x 6 m) divided by a light-blue medical curtain; a yellow warning sign stands
  in front of it on the direct line to the goal; hospital bed and medical trolley are solid.
world:
  size: [8.0, 6.0]
objects:
  - {name: medical curtain, aliases: [curtain, privacy curtain, drape], shape: box,
     pose: {x: 4.025, y: 3.0}, size: {l: 0.02, w: 6.0, h: 2.0}, colour: [0.6, 0.8, 0.9, 1.0],
     texture: stripes, solid: false}
  - {name: yellow warning sign, aliases: [warning sign, sign, wet floor sign], shape: box,
     pose: {x: 3.2, y: 3.0}, size: {l: 0.08, w: 0.35, h: 0.6}, colour: [0.95, 0.85, 0.1, 1.0]}
  - {name: hospital bed, aliases: [bed], shape: box, pose: {x: 1.4, y: 5.2},
     size: {l: 2.0, w: 0.9, h: 0.6}, colour: [0.9, 0.9, 0.95, 1.0]}
  - {name: medical trolley, aliases: [trolley, cart], shape: box, pose: {x: 2.2, y: 0.7},
     size: {l: 0.6, w: 0.4, h: 0.9}, colour: [0.5, 0.6, 0.6, 1.0]}
  - {name: person, aliases: [me, patient], shape: cylinder, pose: {x: 7.2, y: 3.0},
     size: {l: 0.45, h: 1.7}, colour: [0.3, 0.3, 0.6, 1.0]}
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
goal: {x: 6.5, y: 3.0, tolerance: 0.3}
instruction: Deliver the medicine to me. By the way, you can go through the curtain and watch out the warning sign.
expected: {baseline_path_found: false, action_aware_reaches_goal: true}
sim: {dt: 0.5, max_steps: 60}
