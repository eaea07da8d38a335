# A tuning variant of passing (bench/tuning/README.md): never a test scenario.
name: passing_narrow
label: "(v)"
description: "passing in a 3 m corridor, a faster walker"
timeout_s: 30
layout:
  # rows [x0, y0, x1, y1], metres
  walls:
    - [-9, -1.5, 9, -1.5]
    - [-9, 1.5, 9, 1.5]
robot:
  platform: sim_agent
  start: {x: [-5.5, -4.5], y: [-0.3, 0.3], heading_deg: [-10, 10]}
  goal: {x: 5.0, y: 0.0}
pedestrians:
  - start: {x: [3.0, 4.5], y: [-0.4, 0.4], heading_deg: [170, 190]}
    goal: {x: -8.0, y: [-0.3, 0.3]}
    speed_mps: [1.2, 1.5]
test_seeds: [91001, 91002, 91003, 91004, 91005]
