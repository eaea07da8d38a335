# The social force model calibrated on real crowds (ETH/UCY; docs/crowds.md, "Calibration").
# Fitted on biwi_hotel, crowds_zara01, students001; held out: biwi_eth. Fitted by:
#   socnav crowds calibrate --train data/eth_ucy/biwi_hotel.txt data/eth_ucy/crowds_zara01.txt data/eth_ucy/students001.txt --test data/eth_ucy/biwi_eth.txt --out configs/sim/eth_ucy_no_biwi_eth.yaml
# Fitted parameters (NLopt's LN_SBPLX from paper's values):
#   social_force.lambda, social_force.gamma, social_force.n, social_force.n_prime, dynamics.k_soc, dynamics.k_des, dynamics.velocity_retention
# Stopped after 500 evaluations: the budget of 500 evaluations is spent.
# Training ADE (the mean of the scenes' ADE): 0.4681 m with paper, 0.4232 m fitted.
# Every other value is paper's.

social_force:
  lambda: 9.798
  gamma: 0.05
  n: 1.42
  n_prime: 3.444
  neighbour_range_m: 3
  fov_deg: 70
  dodge_right: true

dynamics:
  k_soc: 7.795
  k_des: 1.949
  k_obs: 0
  obstacle_sigma_m: 0.8
  obstacle_range_m: 2
  velocity_retention: 0.8013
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
