#!/usr/bin/env bash
# Issue 39: one fold of training on real crowds. BC and GAIL trained on the six scenarios
# plus three real crowds (ETH, HOTEL, UNIV, reactive; `socnav pipeline --preset
# real_crowds_no_zara1`, one training seed), against the six-scenario BC and gail_socnav of
# the same training seed (runs/final/seed_1), on the held-out ZARA1 in both modes and on the
# six: test seeds and 50 randomized windows each. Nothing here chooses anything.
set -euo pipefail
socnav=${SOCNAV:-build/apps/socnav/socnav}
fold=${FOLD:-runs/real_crowds_no_zara1}
six_run=${SIX:-runs/final/seed_1}
out=${OUT:-$fold/against_six}
scenarios="--scenario crowd_zara1 --scenario crowd_zara1_replay --scenario passing --scenario overtaking"
scenarios="$scenarios --scenario crossing --scenario group_passing_out --scenario group_passing_between"
scenarios="$scenarios --scenario group_crossing"
# shellcheck disable=SC2086
"$socnav" evaluate $scenarios --seeds 50 --out "$out" --force \
  --policy "bc_six=$six_run/bc/best.pt" --policy "bc_crowds=$fold/bc/best.pt" \
  --policy "gail_six=$six_run/gail_socnav/best.pt" --policy "gail_crowds=$fold/gail_socnav_crowds_no_zara1/best.pt" \
  --policy expert --policy straight
