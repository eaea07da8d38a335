name: crowd_hotel
label: "(k)"
description: "Real people on the pavement before a hotel in Zurich (BIWI HOTEL recording), reactive: the robot crosses the pavement through their flow."
# the recording's own coordinates; its people walk along y between the hotel and the tram
# stop, inside x = -2.3 to 4.1 (the pavement's two edges, where the annotations stop)
timeout_s: 40
layout:
  walls:
    - [-2.7, -10.5, -2.7, 4.5]
    - [4.5, -10.5, 4.5, 4.5]
robot:
  platform: sim_agent
  start: {x: -2.0, y: [-6.0, 0.0], heading_deg: [-10, 10]}
  goal: {x: 3.8, y: [-6.0, 0.0]}
crowd:
  recording: ../../data/eth_ucy/biwi_hotel.txt
  mode: reactive
  window_start_s: [0, 680]
# the first ten seeds from 22001 on where the social-force expert, reactive and replayed, reaches
# the goal and meets someone within 3 m (research/real_crowds/select_test_seeds.sh): of 18
# tried, it failed 1 reactive and 3 replayed, and met nobody in 5
test_seeds: [22002, 22004, 22005, 22006, 22010, 22011, 22015, 22016, 22017, 22018]
