# Tuning variant (not a shipped recipe): the critic as the only learned cost. No time and no
# proximity cost, so nothing but the critic pays for the metrics; the collision cost and the
# anchor stay. Actions read in the expert's spread (research/critic_actions/README.md).
base: ../../configs/train/gail_socnav.yaml
cost:
  time: 0.0
  proximity_weight: 0.0
critic:
  action_scaling: expert_spread
