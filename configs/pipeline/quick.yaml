# The main job (`make demo`): every stage of the paper at a scale that runs in minutes on
# 2 cores. The data set is the full 10,000-pair DART set (collection takes seconds); BC
# and GAIL are short.
collect: dart        # configs/collect/
bc: bc_quick         # configs/train/
gail: gail_quick     # configs/train/ (socnav's recipe, short); a list trains several
gail_collect: gail_demos   # GAIL's critic learns the expert's own episodes, without DART's noise
evaluate:
  seeds: 10          # randomized episodes per scenario, besides the 10 test seeds
  scenarios: []      # all six
  baselines: [expert, straight, untrained]   # besides BC and GAIL
  threads: 2
