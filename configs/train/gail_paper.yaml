# GAIL at the paper's scale (Sec. III-B, Algorithm 1): 300 iterations, each sampling
# 3 episodes from each of 6 randomly drawn scenario simulations (about 1,000 pairs).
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
cost:
  # added to the normalised critic cost (mean 0, std 1 per step) on contact; the paper's
  # collision penalty, on the scale of about ten typical steps
  collision: 10.0
  gamma: 0.995
  lambda: 0.97
critic:
  # the paper's Fig. 5b: one feature stream, the desired force, the action, a scalar
  channels: 16
  hidden: 64
  learning_rate: 5.0e-5
  rmsprop_alpha: 0.9   # Keras's rho, as InfoGAIL
  clip: 0.01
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
value:
  channels: 16
  hidden: 64
  learning_rate: 1.0e-3
  epochs: 5
  batch_size: 128
  chunk_size: 32
evaluation:
  every: 10
  episodes_per_scenario: 5   # held-out seeds, deterministic: picks best.pt
checkpoint_every: 10
