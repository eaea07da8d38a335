name: crowd_eth
label: "(j)"
description: "Real people at the entrance of ETH Zurich (BIWI ETH recording), reactive: the robot crosses their main flow."
# the recording's own coordinates; its people walk mostly along x, the robot crosses along y
# through the busiest stretch (half the annotations lie within 2 m of y = 5.4)
timeout_s: 40
layout:
  # an open forecourt: the recording holds no wall the crossing meets
  walls: []
robot:
  platform: sim_agent
  start: {x: [3.5, 7.5], y: [0.5, 1.0], heading_deg: [80, 100]}
  goal: {x: [4.5, 6.5], y: 9.8}
crowd:
  recording: ../../data/eth_ucy/biwi_eth.txt
  mode: reactive
  # any 40 s window of the 773 s recording
  window_start_s: [0, 730]
# the first ten seeds from 21001 on where the social-force expert, reactive and replayed, reaches
# the goal and meets someone within 3 m (research/real_crowds/select_test_seeds.sh): of 17
# tried, it failed 0 reactive and 3 replayed, and met nobody in 4
test_seeds: [21001, 21002, 21003, 21004, 21008, 21009, 21012, 21014, 21016, 21017]
