name: pillar_corridor
label: "(g)"
description: "A pillar stands in the middle of a 4 m corridor; a pedestrian walks toward the robot, and both must pass it."
timeout_s: 30
layout:
  walls:
    - [-9, -2, 9, -2]
    - [-9, 2, 9, 2]
obstacles:
  # a round pillar, floor to ceiling, near the corridor's centre line
  - shape: cylinder
    centre: {x: [-0.5, 0.5], y: [-0.3, 0.3]}
    radius_m: [0.25, 0.4]
    height_m: 2.5
robot:
  platform: sim_agent
  start: {x: [-5.5, -4.5], y: [-0.3, 0.3], heading_deg: [-10, 10]}
  goal: {x: 5.0, y: 0.0}
pedestrians:
  - start: {x: [3.0, 4.5], y: [-0.4, 0.4], heading_deg: [170, 190]}
    goal: {x: -8.0, y: [-0.3, 0.3]}
    speed_mps: [1.0, 1.3]
test_seeds: [7001, 7002, 7003, 7004, 7005, 7006, 7007, 7008, 7009, 7010]
