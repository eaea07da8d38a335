# A tuning variant of group_passing_between (bench/tuning/README.md): never a test scenario.
name: group_passing_between_narrow
label: "(v)"
description: "passing between two walkers 1.6-1.8 m apart"
timeout_s: 30
layout:
  walls:
    - [-9, -2, 9, -2]
    - [-9, 2, 9, 2]
robot:
  platform: sim_agent
  start: {x: [-5.5, -4.5], y: [-0.2, 0.2], heading_deg: [-10, 10]}
  goal: {x: 5.0, y: 0.0}
groups:
  # 1.6-1.8 m centre to centre leaves a 1.1-1.3 m gap
  - size: 2
    spacing_m: [1.6, 1.8]
    start: {x: [3.0, 4.5], y: [-0.15, 0.15], heading_deg: [175, 185]}
    goal: {x: -8.0, y: [-0.15, 0.15]}
    speed_mps: [1.0, 1.2]
test_seeds: [95001, 95002, 95003, 95004, 95005]
