# A small expert data set for the Python examples: two scenarios, 20,000 pairs (4,000 held
# out), DART noise on the expert's driving (labels stay noise-free), every 2nd step.
#   socnav collect --config examples/small_dataset.yaml --out data/small.h5
scenarios: [passing, crossing]
sim_config: paper
sensor_config: paper
platform: ""
seed: 7
pairs: 20000
eval_pairs: 4000
eval_every_episodes: 5
record_every_steps: 2
pedestrian_perspectives: 1
expert_noise_std: 0.2
threads: 2
