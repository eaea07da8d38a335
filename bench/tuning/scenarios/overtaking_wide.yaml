# A tuning variant of overtaking (bench/tuning/README.md): never a test scenario.
name: overtaking_wide
label: "(v)"
description: "overtaking a 0.4-0.6 m/s walker in a 4 m corridor"
timeout_s: 30
layout:
  walls:
    - [-9, -2, 11, -2]
    - [-9, 2, 11, 2]
robot:
  platform: sim_agent
  start: {x: [-5.5, -4.5], y: [-0.2, 0.2], heading_deg: [-10, 10]}
  goal: {x: 6.0, y: 0.0}
pedestrians:
  - start: {x: [-3.0, -2.0], y: [-0.3, 0.3], heading_deg: [-5, 5]}
    goal: {x: 10.0, y: [-0.3, 0.3]}
    speed_mps: [0.4, 0.6]
test_seeds: [92001, 92002, 92003, 92004, 92005]
