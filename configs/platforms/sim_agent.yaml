# A robot with pedestrian speed, used by default in simulation so that it can
# overtake a slow walker (the Turtlebot3 tops out at 0.26 m/s).
name: sim_agent
max_speed_mps: 1.2
max_turn_rate_rps: 3.0
max_accel_mps2: 2.0
max_angular_accel_rps2: 10.0
radius_m: 0.25
height_m: 1.0
heading_gain_per_s: 5.0
camera:
  # a pedestrian-mounted camera, as in the paper's data collection
  height_m: 1.0
  forward_offset_m: 0.0
  pitch_deg: 0.0
