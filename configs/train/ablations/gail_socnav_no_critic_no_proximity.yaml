# Ablation of the frozen gail_socnav (docs/gail.md, "Ablations"): neither the critic nor
# the proximity cost: the time and collision costs and the anchor alone.
base: ../gail_socnav.yaml
cost:
  critic_weight: 0.0
  proximity_weight: 0.0
