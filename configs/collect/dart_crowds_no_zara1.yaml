# The DART recipe of dart.yaml on the six scenarios and three of the four real crowds
# (reactive: crowd_eth, crowd_hotel, crowd_univ), leaving ZARA1 out for the test: 15,000
# pairs, 1,667 per scenario as in the six-scenario set. Everything else as dart.yaml.
scenarios: [passing, overtaking, crossing, group_passing_out, group_passing_between, group_crossing, crowd_eth, crowd_hotel, crowd_univ]
sim_config: paper
sensor_config: paper
platform: ""
seed: 2018
pairs: 15000
eval_pairs: 3000
eval_every_episodes: 5
record_every_steps: 2
pedestrian_perspectives: 1
expert_noise_std: 0.2
threads: 2
