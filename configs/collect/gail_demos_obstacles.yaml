# GAIL's demonstrations (gail_demos.yaml: the expert without noise) on the six scenarios
# and the three with static obstacles: 15,000 pairs.
scenarios: [passing, overtaking, crossing, group_passing_out, group_passing_between, group_crossing, pillar_corridor, doorway, hall_boxes]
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
