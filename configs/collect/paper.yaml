# The paper's expert data set: 10,000 state-action pairs from all six scenarios, from
# the robot's and from pedestrians' perspectives, 2,000 held out for evaluation (whole
# episodes, never single frames), about equal per scenario.
scenarios: [passing, overtaking, crossing, group_passing_out, group_passing_between, group_crossing]
sim_config: paper
sensor_config: paper
# empty: each scenario's own robot platform (sim_agent)
platform: ""
# episode k runs with seed derive(seed, k); the scenarios' fixed test seeds are never used
seed: 2018
pairs: 10000
eval_pairs: 2000
# within a scenario every 5th episode is held out while the evaluation split has room
eval_every_episodes: 5
# every control step (10 Hz)
record_every_steps: 1
# each episode records the robot's camera and one pedestrian's
pedestrian_perspectives: 1
threads: 2
