# The paper's own setting: BC learns from the expert's noise-free episodes (no DART noise),
# so it drifts in closed loop (covariate shift), and GAIL starts from it. Both GAIL stages
# are the frozen gail_socnav and its ablation without the critic, from the same BC start of
# each training seed: what the critic adds where BC leaves something to fix
# (docs/gail.md, "A start where the critic has something to fix"):
#   socnav pipeline --preset plain_bc --seeds 5 --out runs/plain_bc
# BC and GAIL's critic read the same data set (configs/collect/gail_demos.yaml).
collect: gail_demos
bc: bc_paper
gail: [gail_socnav, ../train/ablations/gail_socnav_no_critic.yaml]
evaluate:
  seeds: 50
  scenarios: [passing, overtaking, crossing, group_passing_out, group_passing_between, group_crossing]
  baselines: [expert, straight]
  threads: 2
