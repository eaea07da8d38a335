# The paper's scale on nine scenarios: the six and the three with static obstacles
# (pillar_corridor, doorway, hall_boxes). 15,000 DART pairs for BC, 15,000 noise-free
# demonstrations for GAIL's critic, socnav's GAIL recipe, and the evaluation on every
# scenario's test seeds and 50 randomized seeds. docs/results.md, "Static obstacles",
# compares these policies with the paper preset's, trained without obstacles.
collect: dart_obstacles
bc: bc_paper
gail: gail_socnav_obstacles
gail_collect: gail_demos_obstacles
evaluate:
  seeds: 50
  scenarios: [passing, overtaking, crossing, group_passing_out, group_passing_between, group_crossing, pillar_corridor, doorway, hall_boxes]
  baselines: [expert, straight]
  threads: 2
