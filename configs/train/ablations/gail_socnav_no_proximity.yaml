# Ablation of the frozen gail_socnav (docs/gail.md, "Ablations"): no proximity cost, so
# the critic, the time and collision costs and the anchor.
base: ../gail_socnav.yaml
cost:
  proximity_weight: 0.0
