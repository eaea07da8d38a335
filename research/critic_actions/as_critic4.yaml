# Tuning variant: action_spread with the critic four times the weight.
base: gail_socnav_action_spread.yaml
cost:
  critic_weight: 4.0
