# The social force model calibrated on real crowds (ETH/UCY; docs/crowds.md, "Calibration").
# Fitted on biwi_eth, biwi_hotel, crowds_zara01; held out: students001. Fitted by:
#   socnav crowds calibrate --train data/eth_ucy/biwi_eth.txt data/eth_ucy/biwi_hotel.txt data/eth_ucy/crowds_zara01.txt --test data/eth_ucy/students001.txt --out configs/sim/eth_ucy_no_students001.yaml
# Fitted parameters (NLopt's LN_SBPLX from paper's values):
#   social_force.lambda, social_force.gamma, social_force.n, social_force.n_prime, dynamics.k_soc, dynamics.k_des, dynamics.velocity_retention
# Stopped after 468 evaluations: a step moved every parameter by less than 0.0001 of its value.
# Training ADE (the mean of the scenes' ADE): 0.4570 m with paper, 0.4410 m fitted.
# Every other value is paper's.

social_force:
  lambda: 6.441
  gamma: 0.09368
  n: 0.687
  n_prime: 2.469
  neighbour_range_m: 3
  fov_deg: 70
  dodge_right: true

dynamics:
  k_soc: 7.418
  k_des: 1.972
  k_obs: 0
  obstacle_sigma_m: 0.8
  obstacle_range_m: 2
  velocity_retention: 0.8
  max_turn_rate_dps: 100
  target_switch_radius_m: 0.7
  contact:
    enabled: true
    sweeps: 4

obstacles:
  k: 6
  sigma_m: 0.25
  range_m: 1
  k_tangential: 1
  keep_right: 0.2

groups:
  k_coherence: 1.5
  k_repulsion: 1.5
  ramp_m: 0.5

timing:
  control_dt_s: 0.1
  substeps: 1

episode:
  goal_radius_m: 0.3
  on_collision: end
