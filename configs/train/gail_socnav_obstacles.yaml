# socnav's GAIL recipe (gail_socnav.yaml) on the six scenarios and the three with static
# obstacles; everything else as gail_socnav.yaml.
iterations: 300
seed: 1
threads: 2
world:
  scenarios: [passing, overtaking, crossing, group_passing_out, group_passing_between, group_crossing, pillar_corridor, doorway, hall_boxes]
  sim: paper
  sensors: paper       # must match the data set and the BC checkpoint
  platform: ""         # the BC start's (recorded from its data set); another is refused
sampling:
  draws: 6
  # twice the paper's 3: with 18 episodes an iteration's gradient was mostly noise
  episodes_per_draw: 6
  horizon_s: 0         # 0: each scenario's time limit, the fixed horizon of every episode
policy:
  train: head          # the fully connected layers; the trunk stays BC's (docs/gail.md, "Speed")
  # BC's e^-1 made 10-40% of the sampled episodes collide
  initial_std: 0.07
cost:
  # a collision ends the episode and so saves the rest of the horizon's cost: about 3 per
  # step here (the time cost, the critic's log 2 at the expert's level, the proximity cost),
  # 466 over 300 steps discounted. It must cost more: at 200 a collision half-way cost about
  # as much as 2 s of travel, and the policies took the risk (docs/gail.md, v19a)
  collision: 600.0
  # a dense cost for every metre the robot's centre comes closer than 1.2 m to a person's
  proximity_weight: 2.0
  proximity_range_m: 1.2
  # a cost of every step until the episode ends: finishing sooner pays
  time: 2.0
  gamma: 0.995
  lambda: 0.97
critic:
  # fully connected layers on BC's trunk features (trained to see people: the social-force
  # head reads them), standardised by their spread over the expert's frames, the desired
  # force and the executed action; kept Lipschitz by a gradient penalty (WGAN-GP) instead
  # of clipping, which made the paper's critic blind to the depth image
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
  # 0.01 made the standard deviation grow (0.15 -> 0.31); none let it collapse in the paper run
  entropy_coefficient: 0.002
anchor:
  # a restoring force toward the BC start's own actions on the iteration's states: without
  # it 300 noisy TRPO steps are a random walk that only ever slows the robot down. It holds
  # the forward component (speed) from below only and leaves the steering almost free
  to: bc_start
  weight: 100.0
  decay: 1.0
  lateral_share: 0.05
  faster_free: true
  batch_size: 512
value:
  input: bc_features   # and the time fraction and the goal distance (docs/gail.md)
  hidden: 64
  learning_rate: 1.0e-3
  epochs: 5
  batch_size: 128
  chunk_size: 32
evaluation:
  every: 10
  episodes_per_scenario: 10
  # evaluation_score: a tenth more distance is worth 0.05; time within 3% of BC's is free,
  # each hundredth beyond costs 0.02
  min_dist_weight: 0.5
  travel_time_weight: 2.0
  travel_time_slack: 0.03
checkpoint_every: 10
