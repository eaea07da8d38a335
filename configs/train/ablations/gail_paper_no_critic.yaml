# Ablation of the frozen paper-like gail_paper (docs/gail.md, "Ablations"): no critic, so
# TRPO on the collision cost and the entropy term alone.
base: ../gail_paper.yaml
cost:
  critic_weight: 0.0
