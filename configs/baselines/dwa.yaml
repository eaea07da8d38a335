# The Dynamic Window Approach (Fox, Burgard and Thrun, "The Dynamic Window Approach to
# Collision Avoidance", 1997) as a baseline: among the (v, omega) the robot can reach
# within one window step under its acceleration limits, the one that maximises
#   heading_weight * heading + clearance_weight * clearance + velocity_weight * velocity
# (each term normalised over the window), among those that can still brake before the
# nearest obstacle on their arc. The weights are the paper's (alpha 2, beta 0.2, gamma
# 0.2). It reads the true positions and velocities of the people its camera could see
# (moving them on at constant velocity along the arc) and the walls and obstacles:
# privileged information the learned policies do not have.
heading_weight: 2.0
clearance_weight: 0.2
velocity_weight: 0.2
window_step_s: 0.25      # the dynamic window: what the accelerations reach in this time (the paper's 0.25 s)
horizon_s: 2.0           # how far each (v, omega) arc is followed
speed_samples: 11
turn_samples: 21
clearance_cap_m: 2.0     # clearance beyond this counts as this (the paper caps it too)
safety_margin_m: 0.05    # added to the robot's radius
