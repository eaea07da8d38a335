# Ablation of the frozen gail_socnav (docs/gail.md, "Ablations"): no critic, so shaped
# reinforcement learning alone on the time, proximity and collision costs and the anchor.
base: ../gail_socnav.yaml
cost:
  critic_weight: 0.0
