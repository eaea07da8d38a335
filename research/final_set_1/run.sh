#!/usr/bin/env bash
# The measurement of issue 34 on the final seed set, written and committed before it ran,
# and run once. Nothing in the recipes, the seed set or these commands may change after
# its first run; a later change needs a new final set (docs/evaluation.md, "Seed sets").
#
# Trained first (runs/final): the paper preset's chain for training seeds 1-5, then the
# ablations preset's for seeds 1-3, which reuses the collections, BCs and both recipes'
# GAIL stages and trains only the four ablations:
#   socnav pipeline --preset paper --seeds 5 --out runs/final
#   socnav pipeline --preset ablations --seeds 3 --out runs/final
#
# Three evaluations of the same episodes (50 final seeds a scenario, every policy
# deterministic), each with another reference for the paired differences:
#   main:   every method against BC (the headline: gail_socnav vs BC, last vs best.pt)
#   critic: gail_socnav against its ablations (what the critic and the proximity cost add)
#   paper:  gail_paper against gail_paper without its critic
set -euo pipefail
set -f  # the seed_* patterns are evaluate's to expand, not the shell's
socnav=${SOCNAV:-build/apps/socnav/socnav}
run=${RUN:-runs/final}
out=${OUT:-$run/final_set}
m() { echo "--policy $1=$run/seed_*/$2"; }
# the six scenarios the policies were trained on (evaluate's default is every scenario
# in configs/, the obstacle ones too: fixed before any result was seen, after the first
# start showed 450 episodes a checkpoint)
six="--scenario passing --scenario overtaking --scenario crossing --scenario group_passing_out"
six="$six --scenario group_passing_between --scenario group_crossing"

# shellcheck disable=SC2046
"$socnav" evaluate --seed-set final $six --out "$out/main" \
  $(m bc bc/best.pt) \
  $(m gail_socnav gail_socnav/best.pt) $(m gail_socnav_last gail_socnav/last.pt) \
  $(m gail_paper gail_paper/best.pt) $(m gail_paper_last gail_paper/last.pt) \
  $(m no_critic gail_socnav_no_critic/best.pt) $(m no_proximity gail_socnav_no_proximity/best.pt) \
  $(m neither gail_socnav_no_critic_no_proximity/best.pt) $(m paper_no_critic gail_paper_no_critic/best.pt) \
  --policy expert --policy straight

# shellcheck disable=SC2046
"$socnav" evaluate --seed-set final $six --out "$out/critic" \
  $(m gail_socnav gail_socnav/best.pt) $(m no_critic gail_socnav_no_critic/best.pt) \
  $(m no_proximity gail_socnav_no_proximity/best.pt) $(m neither gail_socnav_no_critic_no_proximity/best.pt) \
  $(m gail_socnav_last gail_socnav/last.pt) $(m no_critic_last gail_socnav_no_critic/last.pt)

# shellcheck disable=SC2046
"$socnav" evaluate --seed-set final $six --out "$out/paper" \
  $(m gail_paper gail_paper/best.pt) $(m paper_no_critic gail_paper_no_critic/best.pt)

for e in main critic paper; do "$socnav" report "$out/$e"; done
