# A tuning variant of group_passing_out (bench/tuning/README.md): never a test scenario.
name: group_passing_out_three
label: "(v)"
description: "a group of three passing on the left"
timeout_s: 30
layout:
  walls:
    - [-9, -2, 9, -2]
    - [-9, 2, 9, 2]
robot:
  platform: sim_agent
  start: {x: [-5.5, -4.5], y: [-0.3, 0.1], heading_deg: [-10, 10]}
  goal: {x: 5.0, y: 0.0}
groups:
  # 0.6-0.7 m centre to centre leaves a 0.1-0.2 m gap: no room for a 0.5 m robot. The
  # group walks on the robot's left half, so that its nearest member is always to the
  # robot's left: a social-force walker aimed at a gap would try to squeeze through it.
  - size: 3
    spacing_m: [0.6, 0.7]
    start: {x: [3.0, 4.5], y: [0.75, 0.95], heading_deg: [170, 190]}
    goal: {x: -8.0, y: [0.75, 0.95]}
    speed_mps: [1.0, 1.2]
test_seeds: [94001, 94002, 94003, 94004, 94005]
