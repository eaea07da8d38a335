name: overtaking
label: "(b)"
description: "A slow pedestrian (0.5 m/s) walks ahead of the robot in a 3 m corridor; the robot overtakes."
timeout_s: 30
layout:
  walls:
    - [-9, -1.5, 11, -1.5]
    - [-9, 1.5, 11, 1.5]
robot:
  platform: sim_agent
  start: {x: [-5.5, -4.5], y: [-0.2, 0.2], heading_deg: [-10, 10]}
  goal: {x: 6.0, y: 0.0}
pedestrians:
  - start: {x: [-3.0, -2.0], y: [-0.3, 0.3], heading_deg: [-5, 5]}
    goal: {x: 10.0, y: [-0.3, 0.3]}
    speed_mps: [0.45, 0.55]
test_seeds: [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008, 2009, 2010]
