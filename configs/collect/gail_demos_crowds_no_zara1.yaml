# GAIL's demonstrations (gail_demos.yaml: the expert without noise) on the six scenarios
# and three of the four real crowds (reactive: crowd_eth, crowd_hotel, crowd_univ), leaving
# ZARA1 out for the test, as dart_crowds_no_zara1.yaml.
scenarios: [passing, overtaking, crossing, group_passing_out, group_passing_between, group_crossing, crowd_eth, crowd_hotel, crowd_univ]
sim_config: paper
sensor_config: paper
platform: ""
seed: 2018
pairs: 15000
eval_pairs: 3000
eval_every_episodes: 5
record_every_steps: 3
pedestrian_perspectives: 1
expert_noise_std: 0.0
threads: 2
