# ORCA (van den Berg, Guy, Lin and Manocha, "Reciprocal n-Body Collision Avoidance", 2011)
# as a baseline: the robot picks the velocity nearest its preferred one (full speed toward
# the goal) that keeps out of every velocity obstacle for the time horizon. It reads the
# true positions and velocities of the people its camera could see (within far_m and the
# field of view) and the walls and obstacles near it: privileged information the learned
# policies do not have. The values are those of RVO2's examples and of CrowdNav's ORCA
# baseline (Chen et al. 2019) where the paper leaves them open.
neighbour_range_m: 10.0       # people further than this (or than the camera's far_m) are not considered
time_horizon_s: 5.0           # against people (CrowdNav: 5)
obstacle_time_horizon_s: 5.0  # against walls and obstacles
# a differential-drive robot lags the holonomic velocity ORCA picks: a margin added to its
# radius. 0.05 left the robot touching the walker it overtakes in 15 of 20 episodes of the
# tuning variant overtaking_wide (bench/tuning), 0.1 in 6, 0.2 in none
safety_margin_m: 0.2
# the share of the avoidance the robot takes (0.5: reciprocal, the paper's; 1: all of it)
responsibility: 0.5
# the preferred speed falls linearly within this distance of the goal
slow_down_m: 0.5
