# Depth camera for data collected for the Turtlebot3 Waffle: the paper preset's camera
# (80 x 50, 70 degrees, 3.5 m), and pedestrians' cameras at the Waffle's camera height
# (its R200, 0.104 m), so that every frame of the data set is seen from the height the
# policy will see from on the robot.
camera:
  width_px: 80
  height_px: 50
  hfov_deg: 70.0
  near_m: 0.05
  far_m: 3.5
  # off in the paper preset; a stereo camera's imperfections when enabled
  noise:
    enabled: false
    # sigma = sigma_base_m + sigma_per_m2 * depth^2 (stereo error grows with depth squared)
    sigma_base_m: 0.001
    sigma_per_m2: 0.0025
    dropout_probability: 0.02
    quantisation_m: 0.001

scene:
  wall_height_m: 2.5

# a camera carried by a pedestrian, at the Waffle's camera height
pedestrian_mount:
  height_m: 0.104
  forward_offset_m: 0.0
  pitch_deg: 0.0
