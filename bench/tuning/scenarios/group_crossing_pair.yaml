# A tuning variant of group_crossing (bench/tuning/README.md): never a test scenario.
name: group_crossing_pair
label: "(v)"
description: "a pair crossing faster"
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
  - size: 2
    spacing_m: [0.6, 0.75]
    start: {x: [-0.3, 0.3], y: [-4.5, -3.0], heading_deg: [80, 100]}
    goal: {x: [-0.3, 0.3], y: 8.0}
    speed_mps: [1.2, 1.4]
test_seeds: [96001, 96002, 96003, 96004, 96005]
