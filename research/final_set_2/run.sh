#!/usr/bin/env bash
# The measurement on the second final seed set (final_2), written and committed before it
# ran, and run once. The chain is frozen at 344f802 (configs/pipeline/plain_bc.yaml: BC on
# the expert's noise-free episodes, then the frozen gail_socnav and its ablation without
# the critic, from the same BC start of each training seed); nothing in it, the seed set or
# these commands may change after the first run (docs/evaluation.md, "Seed sets").
#
# Trained first: socnav pipeline --preset plain_bc --seeds 5 --out runs/plain_bc
# (and, for context only, the DART chain of final_set_1 in runs/final: other chains, so
# its rows pair with these by training-seed label only).
#
# What it is to show, fixed before it runs (research/critic_actions/README.md has the
# tuning that led here, one training seed on the tuning variants):
#   - the critic lowers the closed-loop expert gap: gail_socnav - no_critic < 0 with the
#     paired interval over training seeds excluding 0, in at least 4 of the 6 scenarios;
#   - and keeps the safety: gail_socnav's success at least plain BC's and its collision
#     rate at most 0.02 in every scenario.
# Whatever it shows is reported.
#
# Evaluations of the same episodes (50 final_2 seeds a scenario, every policy
# deterministic), each with another reference for the paired differences:
#   main:        every method against the plain BC start
#   critic:      gail_socnav against no_critic (best.pt of each)
#   critic_last: the last iterates, gail_socnav against no_critic
set -euo pipefail
set -f  # the seed_* patterns are evaluate's to expand, not the shell's
socnav=${SOCNAV:-build/apps/socnav/socnav}
run=${RUN:-runs/plain_bc}
dart=${DART:-runs/final}
out=${OUT:-$run/final_2}
m() { echo "--policy $1=$run/seed_*/$2"; }
six="--scenario passing --scenario overtaking --scenario crossing --scenario group_passing_out"
six="$six --scenario group_passing_between --scenario group_crossing"

# shellcheck disable=SC2046
"$socnav" evaluate --seed-set final_2 $six --out "$out/main" \
  $(m bc bc/best.pt) \
  $(m gail_socnav gail_socnav/best.pt) $(m gail_socnav_last gail_socnav/last.pt) \
  $(m no_critic gail_socnav_no_critic/best.pt) $(m no_critic_last gail_socnav_no_critic/last.pt) \
  --policy "dart_bc=$dart/seed_*/bc/best.pt" --policy "dart_gail_socnav=$dart/seed_*/gail_socnav/best.pt" \
  --policy expert --policy straight

# shellcheck disable=SC2046
"$socnav" evaluate --seed-set final_2 $six --out "$out/critic" \
  $(m gail_socnav gail_socnav/best.pt) $(m no_critic gail_socnav_no_critic/best.pt)

# shellcheck disable=SC2046
"$socnav" evaluate --seed-set final_2 $six --out "$out/critic_last" \
  $(m gail_socnav_last gail_socnav/last.pt) $(m no_critic_last gail_socnav_no_critic/last.pt)

for e in main critic critic_last; do "$socnav" report "$out/$e"; done
