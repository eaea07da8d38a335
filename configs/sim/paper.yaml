# Pedestrian simulation, paper preset: the social force model of the paper's Gazebo
# plugin (gym_ped_sim, pedsim style), tuned so that the six scenarios look like people
# walking at our control rate. Every value is validated on load.

social_force:
  # The paper's values (Moussaid et al. 2009 form).
  lambda: 2.0
  gamma: 0.35
  n: 2.0
  n_prime: 3.0
  neighbour_range_m: 3.0
  # 70 degrees as in the plugin's own parameter file; the launch file the paper's robot
  # used says 65, we keep the value the paper text and DESIGN.md state.
  fov_deg: 70.0
  dodge_right: true

dynamics:
  # The plugin's files disagree on the factors (30/10 in one launch, 300/100 in another)
  # and both run at Gazebo's 1 kHz, where the clamp to the preferred speed hides the
  # magnitude of k_des. At our 10 Hz integration we choose the magnitudes from the
  # continuous model instead: k_des = 2 /s is Helbing's relaxation time of 0.5 s, and
  # with velocity_retention = 1 - k_des * dt = 0.8 the speed settles at exactly the
  # preferred speed without leaning on the clamp. k_soc = 12 (k_soc / k_des = 6, twice
  # the plugin's ratio of 3): with the ratio of 3, walkers meeting head-on swerve only
  # at the 3 m neighbour range and pass with 5 cm between their shoulders (the expert
  # robot then grazes people it overtakes in 7 of 60 random episodes); with 6 they pass
  # 0.7 m centre to centre, about the clearance people keep in a corridor, and the
  # swerve is still a smooth curve over 2 s (see runs/demo/expert_trajectories.png).
  k_soc: 12.0
  k_des: 2.0
  # Obstacle force: off in the paper preset (the plugin omits it); implemented and tested.
  k_obs: 0.0
  obstacle_sigma_m: 0.8
  obstacle_range_m: 2.0
  velocity_retention: 0.8
  # The plugin turns the heading at most 0.1 degree per update at 1 kHz: 100 degrees/s.
  max_turn_rate_dps: 100.0
  target_switch_radius_m: 0.7
  # Bodies kept apart (Helbing, Farkas and Vicsek 2000 give the physics; here each substep
  # pushes overlapping pedestrians out of each other, walls and obstacles, 4 sweeps, and
  # takes away the velocity that presses on). Without it people squeezed between boxes
  # (hall_boxes, doorway) or started where a recording has them interpenetrate by up to
  # 0.49 m; the six scenarios never overlap, so their episodes are the same with it.
  contact:
    enabled: true
    sweeps: 4

obstacles:
  # Static obstacles (pillars, boxes, door frames): the walls' exponential force from
  # the nearest obstacle's outline, with a factor of its own so that walls stay as the
  # paper has them. Chosen with the expert on 100 randomized seeds of each obstacle
  # scenario (docs/scenarios.md, "Obstacles"): k = 6 is 2.5 times the strongest
  # desired force (k_des * 1.2 m/s), so a walker heading straight at an obstacle stops
  # 0.23 m short of touching it; sigma 0.25 m and a 1 m range keep the push local
  # (sigma 0.3 m with k 10 swung the robot into the corridor's wall in a quarter of
  # the pillar episodes).
  k: 6.0
  sigma_m: 0.25
  range_m: 1.0
  # The sideways push along the outline, as strong as the normal push when the walker
  # heads squarely in: without it a walker meeting a box face square on stands still.
  k_tangential: 1.0
  # The sideways push leans to the walker's right (dodge_right) by this much, so that
  # people meeting at a pillar take opposite sides.
  keep_right: 0.2

groups:
  # Moussaid et al. 2010 cohesion as in pedsim, with the formation's own spacing as the
  # threshold; weaker than the social force so that a group still yields to a robot.
  k_coherence: 1.5
  k_repulsion: 1.5
  ramp_m: 0.5

timing:
  # 10 Hz control: one World::step, one camera frame, one policy decision. One force
  # update per step is enough: with 2 substeps of 50 ms (retention 0.9) the six
  # scenarios' expert runs differ by at most 0.01 m in min-dist and 0.03 s in travel
  # time, at twice the cost. Collisions are checked along each step's motion, not only
  # at its end, so nothing slips through between updates.
  control_dt_s: 0.1
  substeps: 1

episode:
  goal_radius_m: 0.3
  # end | count: the paper's environment ends the episode on collision.
  on_collision: end
