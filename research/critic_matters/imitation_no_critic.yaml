# Its ablation: the same with critic_weight 0, so collision cost and anchor only.
base: imitation.yaml
cost:
  critic_weight: 0.0
