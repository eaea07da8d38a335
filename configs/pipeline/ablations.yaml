# The paper's scale with the frozen recipes and their ablations, every GAIL stage from the
# same BC start of each training seed (docs/gail.md, "Ablations"):
#   socnav pipeline --preset ablations --seeds 3 --out runs/ablations
# The first two stages are the paper preset's own: with the same --seeds, a run of
# `--preset paper` makes the same collections, BCs and GAIL runs.
collect: dart
bc: bc_paper
gail: [gail_paper, gail_socnav, ../train/ablations/gail_socnav_no_critic.yaml,
       ../train/ablations/gail_socnav_no_proximity.yaml, ../train/ablations/gail_socnav_no_critic_no_proximity.yaml,
       ../train/ablations/gail_paper_no_critic.yaml]
gail_collect: gail_demos
evaluate:
  seeds: 50
  scenarios: [passing, overtaking, crossing, group_passing_out, group_passing_between, group_crossing]
  baselines: [expert, straight]
  threads: 2
