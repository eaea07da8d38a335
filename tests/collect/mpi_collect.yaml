# A tiny data set for mpi_collect_test.py: about 40 episodes (a stop asked on a rank lands
# well before the end), a second or two.
scenarios: [passing, group_passing_out, group_crossing]
sim_config: paper
sensor_config: paper
platform: ""
seed: 2018
pairs: 1200
eval_pairs: 240
eval_every_episodes: 2
record_every_steps: 6
pedestrian_perspectives: 1
threads: 2
