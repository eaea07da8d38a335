name: passing
label: "(a)"
description: "A pedestrian walks head-on toward the robot in a 4 m corridor; they pass each other."
timeout_s: 30
layout:
  # rows [x0, y0, x1, y1], metres
  walls:
    - [-9, -2, 9, -2]
    - [-9, 2, 9, 2]
robot:
  platform: sim_agent
  start: {x: [-5.5, -4.5], y: [-0.3, 0.3], heading_deg: [-10, 10]}
  goal: {x: 5.0, y: 0.0}
pedestrians:
  - start: {x: [3.0, 4.5], y: [-0.4, 0.4], heading_deg: [170, 190]}
    goal: {x: -8.0, y: [-0.3, 0.3]}
    speed_mps: [1.0, 1.3]
test_seeds: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010]
