# A tuning variant of crossing (bench/tuning/README.md): never a test scenario.
name: crossing_far
label: "(v)"
description: "crossing with a faster walker from further away"
timeout_s: 30
layout:
  # two 4 m corridors crossing at the origin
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
pedestrians:
  - start: {x: [-0.5, 0.5], y: [-5.5, -4.0], heading_deg: [80, 100]}
    goal: {x: [-0.3, 0.3], y: 8.0}
    speed_mps: [1.2, 1.4]
test_seeds: [93001, 93002, 93003, 93004, 93005]
