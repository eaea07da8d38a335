# socnav's GAIL recipe at the paper's scale: the paper's Algorithm 1 (300 iterations of 6 x
# 3 episodes, TRPO) with a critic that sees people, a cost that keeps distance, and an
# anchor to the expert while the critic is young. Every choice and its measured effect:
# docs/gail.md ("Two recipes").
# Start it from a behavior-cloning checkpoint (--bc) trained on the same data set (--data).
iterations: 300
seed: 1
threads: 2
world:
  scenarios: []        # all six
  sim: paper
  sensors: paper       # must match the data set and the BC checkpoint
  platform: ""         # each scenario's own
sampling:
  draws: 6
  episodes_per_draw: 3
  horizon_s: 0         # 0: each scenario's time limit, the fixed horizon of every episode
policy:
  train: head          # the fully connected layers; the trunk stays BC's (gail_paper says why)
  initial_std: 0.15    # BC's e^-1 made 10-40% of the sampled episodes collide
cost:
  # a collision ends the episode and so saves the rest of the horizon's cost (about log 2
  # per step at the expert's level, 107 over 300 steps discounted): it must cost more
  collision: 200.0
  # a dense cost for every metre the robot's centre comes closer than 1.2 m to a person's
  proximity_weight: 1.0
  proximity_range_m: 1.2
  gamma: 0.995
  lambda: 0.97
critic:
  # fully connected layers on BC's trunk features (which were trained to see people: the
  # social-force head reads them), the desired force and the executed action, kept
  # Lipschitz by a gradient penalty (WGAN-GP) instead of clipping
  input: bc_features
  lipschitz: gradient_penalty
  gradient_penalty: 10.0
  hidden: 128
  optimizer: adam
  learning_rate: 1.0e-4
  adam_beta1: 0.5
  adam_beta2: 0.9
  batch_size: 128
  steps: 10
  warmup_iterations: 10
  warmup_steps: 100
  chunk_size: 64
trpo:
  max_kl: 0.01
  damping: 0.1
  cg_iterations: 10
  cg_tolerance: 1.0e-10
  line_search_steps: 10
  backtrack_factor: 0.5
  fvp_every: 5
  chunk_size: 100
  entropy_coefficient: 0.01
anchor:
  # DAPG: minus BC's loss on expert pairs in TRPO's objective, fading (half-life ~35 iterations)
  weight: 1.0
  decay: 0.98
  batch_size: 512
value:
  input: bc_features
  hidden: 64
  learning_rate: 1.0e-3
  epochs: 5
  batch_size: 128
  chunk_size: 32
evaluation:
  every: 10
  episodes_per_scenario: 10
  min_dist_weight: 0.2
  travel_time_weight: 0.2
checkpoint_every: 10
