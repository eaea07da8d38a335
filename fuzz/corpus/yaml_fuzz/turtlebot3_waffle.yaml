# ROBOTIS Turtlebot3 Waffle (the paper's robot): limits from its e-manual and its
# navigation parameters (acc_lim_x 2.5, acc_lim_theta 3.2).
name: turtlebot3_waffle
max_speed_mps: 0.26
max_turn_rate_rps: 1.82
max_accel_mps2: 2.5
max_angular_accel_rps2: 3.2
# half the 281 x 306 mm footprint's diagonal, rounded up
radius_m: 0.22
height_m: 0.141
heading_gain_per_s: 3.0
camera:
  # the Waffle's RealSense R200 in its URDF: camera_joint (0.064, -0.065, 0.094) above
  # base_link, which sits 0.010 above the floor
  height_m: 0.104
  forward_offset_m: 0.064
  pitch_deg: 0.0
