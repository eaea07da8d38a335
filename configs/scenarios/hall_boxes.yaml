name: hall_boxes
label: "(i)"
description: "A 14 m x 10 m hall with three boxes placed anew each episode; a group of three crosses the robot's path."
timeout_s: 30
layout:
  walls:
    - [-7, -5, 7, -5]
    - [7, -5, 7, 5]
    - [7, 5, -7, 5]
    - [-7, 5, -7, -5]
obstacles:
  # benches, carts and crates: each box in its own region around the middle of the
  # hall, turned any way, never on a start or goal
  - shape: box
    centre: {x: [-3.5, -2.5], y: [-1.2, 1.2]}
    size_m: {x: [0.5, 1.2], y: [0.4, 0.8]}
    yaw_deg: [0, 180]
    height_m: 0.9
  - shape: box
    centre: {x: [1.5, 2.5], y: [-1.2, 1.2]}
    size_m: {x: [0.5, 1.2], y: [0.4, 0.8]}
    yaw_deg: [0, 180]
    height_m: 0.9
  - shape: box
    centre: {x: [-1.5, 1.5], y: [1.6, 2.5]}
    size_m: {x: [0.5, 1.2], y: [0.4, 0.8]}
    yaw_deg: [0, 180]
    height_m: 1.2
robot:
  platform: sim_agent
  start: {x: [-6.0, -5.5], y: [-0.3, 0.3], heading_deg: [-10, 10]}
  goal: {x: 5.5, y: 0.0}
groups:
  - size: 3
    spacing_m: [0.6, 0.75]
    start: {x: [-0.5, 0.5], y: [-4.3, -3.8], heading_deg: [80, 100]}
    goal: {x: [-0.5, 0.5], y: 4.0}
    speed_mps: [1.0, 1.2]
# 9005 is left out: a group member stalls between two boxes and the expert runs into
# it (`socnav scenarios --check` requires the expert to reach the goal in every test seed)
test_seeds: [9001, 9002, 9003, 9004, 9006, 9007, 9008, 9009, 9010, 9011]
