# Depth camera, paper preset. The real robot crops its RealSense R200 image to 400 x 250;
# the network's input keeps that aspect ratio at 80 x 50. 70 degrees horizontal field of
# view (the vertical one, 47.3 degrees, follows from the aspect ratio), 3.5 m range.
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

# A camera carried by a pedestrian (data collected from pedestrians' perspective), at
# about the height of the paper's data collection.
pedestrian_mount:
  height_m: 1.0
  forward_offset_m: 0.0
  pitch_deg: 0.0
