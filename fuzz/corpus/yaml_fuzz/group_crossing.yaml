name: group_crossing
label: "(f)"
description: "A group of three crosses the robot's path from its right at a crossing of two 4 m corridors."
timeout_s: 30
layout:
  walls:
    - [-9, -2, -2, -2]
    - [-2, -2, -2, -9]
    - [2, -9, 2, -2]
    - [2, -2, 9, -2]
    - [9, 2, 2, 2]
    - [2, 2, 2, 9]
    - [-2, 9, -2, 2]
    - [-2, 2, -9, 2]
robot:
  platform: sim_agent
  start: {x: [-6.0, -5.5], y: [-0.3, 0.3], heading_deg: [-10, 10]}
  goal: {x: 5.0, y: 0.0}
groups:
  - size: 3
    spacing_m: [0.6, 0.75]
    start: {x: [-0.3, 0.3], y: [-4.5, -3.0], heading_deg: [80, 100]}
    goal: {x: [-0.3, 0.3], y: 8.0}
    speed_mps: [1.0, 1.2]
test_seeds: [6001, 6002, 6003, 6004, 6005, 6006, 6007, 6008, 6009, 6010]
