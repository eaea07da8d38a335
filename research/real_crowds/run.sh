#!/usr/bin/env bash
# Issue 39, part 3: the policies among real people. The four real-crowd scenarios in both
# modes (crowd_<scene> reactive, crowd_<scene>_replay), on their ten test seeds and 50
# randomized ones each: the social-force expert, BC and gail_socnav over the five training
# seeds of the first final set's chain (runs/final, the README's headline checkpoints),
# gail_quick from `make demo`, the baselines orca and dwa, and straight. Nothing was trained
# or chosen on these scenarios; their test seeds were chosen by the expert alone
# (select_test_seeds.sh).
set -euo pipefail
set -f  # the seed_* patterns are evaluate's to expand, not the shell's
socnav=${SOCNAV:-build/apps/socnav/socnav}
run=${RUN:-runs/final}
demo=${DEMO:-runs/quick}
out=${OUT:-runs/real_crowds}
scenarios=""
for scene in eth hotel zara1 univ; do scenarios="$scenarios --scenario crowd_$scene --scenario crowd_${scene}_replay"; done

# shellcheck disable=SC2086
"$socnav" evaluate $scenarios --seeds 50 --out "$out" --force \
  --policy "bc=$run/seed_*/bc/best.pt" --policy "gail_socnav=$run/seed_*/gail_socnav/best.pt" \
  --policy "gail_quick=$demo/gail_quick/best.pt" \
  --policy expert --policy orca --policy dwa --policy straight
"$socnav" report "$out"
