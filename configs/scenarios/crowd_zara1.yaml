name: crowd_zara1
label: "(l)"
description: "Real people on a shopping street in Nicosia (UCY ZARA1 recording), reactive: the robot crosses the pavement from the kerb to the shop front."
# the recording's own coordinates; its people walk along x on a pavement whose annotations
# begin sharply at y = 2.3 (the kerb) and thin out past y = 7.6 (the shop front)
timeout_s: 40
layout:
  walls:
    - [-0.5, 2.0, 15.5, 2.0]
    - [-0.5, 8.0, 15.5, 8.0]
robot:
  platform: sim_agent
  start: {x: [3.0, 11.0], y: 2.6, heading_deg: [80, 100]}
  goal: {x: [3.0, 11.0], y: 7.4}
crowd:
  recording: ../../data/eth_ucy/crowds_zara01.txt
  mode: reactive
  window_start_s: [0, 320]
# the first ten seeds from 23001 on where the social-force expert, reactive and replayed, reaches
# the goal and meets someone within 3 m (research/real_crowds/select_test_seeds.sh): of 18
# tried, it failed 1 reactive and 5 replayed, and met nobody in 3
test_seeds: [23002, 23007, 23009, 23010, 23012, 23013, 23014, 23015, 23016, 23018]
