# The expert data set for a policy that runs on the Turtlebot3 Waffle (the paper's robot):
# the dart recipe (configs/collect/dart.yaml) with the robot on the Waffle platform
# (0.26 m/s, 1.82 rad/s, its R200 camera 0.104 m above the floor) and pedestrians'
# cameras at that height too (configs/sensors/turtlebot3_waffle.yaml), so that the
# exported policy sees in training what it will see on the robot. Train with bc_paper,
# export with `socnav export --platform turtlebot3_waffle`.
scenarios: [passing, overtaking, crossing, group_passing_out, group_passing_between, group_crossing]
sim_config: paper
sensor_config: turtlebot3_waffle
platform: turtlebot3_waffle
seed: 2018
pairs: 10000
eval_pairs: 2000
eval_every_episodes: 5
# the Waffle's episodes last about 4.6 times as long as sim_agent's (its top speed is 0.26
# instead of 1.2 m/s); every 8th step keeps about as many episodes per data set as dart's
# every 2nd, and about the same distance between recorded frames of the robot
record_every_steps: 8
pedestrian_perspectives: 1
# DART noise, a fraction of the platform's top speed per axis
expert_noise_std: 0.2
threads: 2
