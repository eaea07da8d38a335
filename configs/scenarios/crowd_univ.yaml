name: crowd_univ
label: "(m)"
description: "A dense crowd of students at the University of Cyprus (UCY students001 recording, up to 75 people at once), reactive: the robot crosses the square."
# the recording's own coordinates; people cross the square in every direction, most along x,
# so the robot crosses along y through its middle
timeout_s: 40
layout:
  # an open square: the recording holds no wall the crossing meets
  walls: []
robot:
  platform: sim_agent
  start: {x: [5.5, 10.0], y: 2.0, heading_deg: [80, 100]}
  goal: {x: [5.5, 10.0], y: 12.0}
crowd:
  recording: ../../data/eth_ucy/students001.txt
  mode: reactive
  window_start_s: [0, 137]
  # students001's people walk closer than any other scene's: a third of them have someone
  # within 0.5 m, one in twenty within 0.30 m. Bodies of 0.15 m overlap in fewer than 5%
  # of its frames, as 0.25 m bodies do in the other three scenes
  radius_m: 0.15
# the first ten seeds from 24001 on where the social-force expert, reactive and replayed, reaches
# the goal and meets someone within 3 m (research/real_crowds/select_test_seeds.sh): of 48
# tried, it failed 21 reactive and 31 replayed, and met nobody in 0
test_seeds: [24002, 24011, 24014, 24016, 24020, 24024, 24036, 24045, 24046, 24048]
