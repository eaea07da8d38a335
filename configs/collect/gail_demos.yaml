# GAIL's demonstrations: the expert's own episodes, without DART's noise, for the critic to
# compare the policy with. GAIL matches the distribution of states and actions it is shown;
# shown dart.yaml's (the robot executing the expert's command plus 20% noise), the policy is
# pulled toward those noisy, slower states: on group_passing_between alone, held-out travel
# time rose to 1.10-1.15 of BC's within 50 iterations, against 1.02-1.03 with this set
# (docs/gail.md, "The critic's demonstrations"). BC keeps learning from dart.yaml's.
scenarios: [passing, overtaking, crossing, group_passing_out, group_passing_between, group_crossing]
sim_config: paper
sensor_config: paper
platform: ""
seed: 2018
pairs: 10000
eval_pairs: 2000
eval_every_episodes: 5
# every 3rd control step: about 170 episodes for the 10,000 pairs (every step: 59)
record_every_steps: 3
pedestrian_perspectives: 1
expert_noise_std: 0.0
threads: 2
