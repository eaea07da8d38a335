# Tuning variant: action_spread with the critic and the collision cost only (no time, no
# proximity cost; the anchor stays).
base: gail_socnav_action_spread.yaml
cost:
  time: 0.0
  proximity_weight: 0.0
