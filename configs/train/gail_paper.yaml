# Paper-like GAIL: the paper's stated recipe (Sec. III-B, Algorithm 1) where it states one,
# a weight-clipped WGAN critic on the depth image (Fig. 5b, RMSprop 5e-5), TRPO, 300
# iterations of 3 episodes from each of 6 randomly drawn scenario simulations, a collision
# cost. It is not the paper's recipe: where the paper is silent or its recipe failed here,
# it deviates (each explained in docs/gail.md, "Two recipes"):
#   - the cost is softplus((score - held-out expert mean) / pooled spread), not the raw score,
#     and episodes run a fixed horizon with an absorbing state, so neither lingering nor
#     crashing pays;
#   - only the fully connected head is trained; the convolutional trunk stays BC's;
#   - the Gaussian starts at std 0.07 (not BC's e^-1), with an entropy term 0.002;
#   - a value network on BC's trunk features, the time fraction and the goal distance (the
#     paper names none);
#   - a collision costs 200 (the paper gives no size);
#   - the critic reads the executed (clipped) action, and its demonstrations are noise-free
#     expert episodes (configs/collect/gail_demos.yaml), not BC's DART set;
#   - best.pt is the checkpoint with the best held-out min-dist / travel-time score, not the
#     last iterate (the pipeline evaluates both).
# Start it from a behavior-cloning checkpoint (--bc); --data gives the critic its demonstrations.
iterations: 300
seed: 1
threads: 2
world:
  scenarios: [passing, overtaking, crossing, group_passing_out, group_passing_between, group_crossing]
  sim: paper
  sensors: paper       # must match the data set and the BC checkpoint
  platform: ""         # the BC start's (recorded from its data set); another is refused
sampling:
  draws: 6
  episodes_per_draw: 3
  horizon_s: 0         # 0: each scenario's time limit, the fixed horizon of every episode
policy:
  # TRPO moves the fully connected layers; the convolutional trunk stays BC's. One trunk
  # pass per iteration then serves TRPO and the value network: 300 iterations in a
  # fraction of the time (docs/gail.md: speed, and the held-out score of both).
  train: head
  # BC's e^-1 (37% of top speed) made 10-40% of the sampled episodes collide; 0.07 keeps
  # the draws near the policy (docs/gail.md, recipe log)
  initial_std: 0.07
cost:
  # a collision ends the episode and so saves the rest of the horizon's cost (about log 2
  # per step at the expert's level, 107 over 300 steps discounted): it must cost more
  collision: 200.0
  gamma: 0.995
  lambda: 0.97
critic:
  # the paper's Fig. 5b: one feature stream, the desired force, the action, a scalar
  input: depth
  lipschitz: clip
  clip: 0.01
  channels: 16
  hidden: 64
  optimizer: rmsprop
  learning_rate: 5.0e-5
  rmsprop_alpha: 0.9   # Keras's rho, as InfoGAIL
  batch_size: 128      # pairs of each side per step
  steps: 5
  warmup_iterations: 10
  warmup_steps: 50
  chunk_size: 32
trpo:
  max_kl: 0.01
  damping: 0.1
  cg_iterations: 10
  cg_tolerance: 1.0e-10
  line_search_steps: 10
  backtrack_factor: 0.5
  fvp_every: 5         # Fisher-vector products on every 5th pair, as OpenAI baselines
  chunk_size: 100
  # without it the standard deviation collapsed (entropy 0.84 -> -1.68 nats in 300
  # iterations); 0.01 made it grow instead (0.15 -> 0.31 in 280 iterations)
  entropy_coefficient: 0.002
value:
  # fully connected layers on BC's trunk features, the time fraction and the goal distance
  # (the paper names no value network)
  input: bc_features
  hidden: 64
  learning_rate: 1.0e-3
  epochs: 5
  batch_size: 128
  chunk_size: 32
evaluation:
  every: 10
  episodes_per_scenario: 10  # held-out seeds, deterministic: picks best.pt
  # evaluation_score: a tenth more distance is worth 0.05; time within 3% of BC's is free,
  # each hundredth beyond costs 0.02
  min_dist_weight: 0.5
  travel_time_weight: 2.0
  travel_time_slack: 0.03
checkpoint_every: 10
