# Issue 39: BC and GAIL trained on the six scenarios and three real crowds (ETH, HOTEL,
# UNIV, reactive), tested on the fourth, ZARA1, in both modes, beside the six; one fold of
# leave one scene out:
#   socnav pipeline --preset real_crowds_no_zara1 --out runs/real_crowds_no_zara1
collect: dart_crowds_no_zara1
bc: bc_paper
gail: gail_socnav_crowds_no_zara1
gail_collect: gail_demos_crowds_no_zara1
evaluate:
  seeds: 50
  scenarios: [passing, overtaking, crossing, group_passing_out, group_passing_between, group_crossing, crowd_zara1, crowd_zara1_replay]
  baselines: [expert, straight]
  threads: 2
