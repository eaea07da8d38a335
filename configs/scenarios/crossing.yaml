name: crossing
label: "(c)"
description: "A pedestrian crosses the robot's path from its right at a crossing of two 4 m corridors."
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
  - start: {x: [-0.5, 0.5], y: [-4.5, -3.0], heading_deg: [80, 100]}
    goal: {x: [-0.3, 0.3], y: 8.0}
    speed_mps: [1.0, 1.2]
test_seeds: [3001, 3002, 3003, 3004, 3005, 3006, 3007, 3008, 3009, 3010]
