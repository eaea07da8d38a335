name: doorway
label: "(h)"
description: "A wall across a 4 m corridor leaves a doorway of about 1.2 m; the robot follows a pedestrian through it while another comes the other way."
timeout_s: 30
layout:
  walls:
    - [-9, -2, 9, -2]
    - [-9, 2, 9, 2]
obstacles:
  # the door frame: two 0.3 m thick, 1.4 m long wall pieces, each placed on its own
  # per seed, so the doorway is 0.8 to 1.6 m wide (1.2 m on average) and off centre by
  # up to 0.4 m; a piece leaves at most 0.2 m to the side wall, too little for the
  # robot (0.5 m across)
  - shape: box
    centre: {x: 0.0, y: [1.1, 1.5]}
    size_m: {x: 0.3, y: 1.4}
    height_m: 2.5
  - shape: box
    centre: {x: 0.0, y: [-1.5, -1.1]}
    size_m: {x: 0.3, y: 1.4}
    height_m: 2.5
robot:
  platform: sim_agent
  start: {x: [-5.5, -4.5], y: [-0.3, 0.3], heading_deg: [-10, 10]}
  goal: {x: 5.0, y: 0.0}
pedestrians:
  - start: {x: [-3.0, -2.0], y: [-1.0, 1.0], heading_deg: [-10, 10]}
    goal: {x: 8.0, y: [-0.5, 0.5]}
    speed_mps: [1.0, 1.3]
  - start: {x: [7.5, 8.5], y: [-1.0, 1.0], heading_deg: [170, 190]}
    goal: {x: -8.0, y: [-0.5, 0.5]}
    speed_mps: [0.6, 0.9]
test_seeds: [8001, 8002, 8003, 8004, 8005, 8006, 8007, 8008, 8009, 8010]
