# The paper's data set recipe with two remedies for behavior cloning's covariate shift
# (a policy trained only on the expert's own states never sees its own mistakes):
# - DART (Laskey et al. 2017): the robot executes the expert's command plus Gaussian noise
#   (20% of its top speed per axis), while the labels stay the noise-free expert's, so the
#   data show the states small errors lead to and how the expert recovers from them;
# - every 2nd control step instead of every one: more episodes (89 instead of 59; a noisy
#   episode lasts longer) for the same 10,000 pairs, and less correlated neighbouring frames.
# paper.yaml stays the paper's recipe.
scenarios: [passing, overtaking, crossing, group_passing_out, group_passing_between, group_crossing]
sim_config: paper
sensor_config: paper
platform: ""
seed: 2018
pairs: 10000
eval_pairs: 2000
eval_every_episodes: 5
record_every_steps: 2
pedestrian_perspectives: 1
expert_noise_std: 0.2
threads: 2
