#!/usr/bin/env bash
# Issue 39, part 4: bodies that never overlap. The deepest overlap between bodies over
# 1,000 expert episodes of every scenario, without the contact (the paper preset as it was
# before dynamics.contact) and with it (the paper preset now); then the expert's table on
# the nine designed scenarios (test seeds and 50 randomized) both ways, to show that only
# episodes where bodies overlapped change.
set -euo pipefail
socnav=${SOCNAV:-build/apps/socnav/socnav}
out=${OUT:-runs/body_contact}
mkdir -p "$out"
sed 's/^    enabled: true$/    enabled: false/' configs/sim/paper.yaml > "$out/paper_without_contact.yaml"
grep -q "enabled: false" "$out/paper_without_contact.yaml"
for preset in "$out/paper_without_contact.yaml" paper; do
  echo "== $preset"
  for scenario in $("$socnav" scenarios | awk '{print $1}'); do
    # without the contact the expert may fail a test seed chosen with it: the check's error
    # does not hide the overlaps, printed first
    "$socnav" scenarios --check "$scenario" --sim-config "$preset" --overlaps 1000 2>&1 | grep "bodies over" || true
  done
done
nine="--scenario passing --scenario overtaking --scenario crossing --scenario group_passing_out"
nine="$nine --scenario group_passing_between --scenario group_crossing --scenario pillar_corridor"
nine="$nine --scenario doorway --scenario hall_boxes"
# shellcheck disable=SC2086
"$socnav" evaluate --policy expert $nine --seeds 50 --sim-config "$out/paper_without_contact.yaml" \
  --out "$out/expert_without" --force > /dev/null
# shellcheck disable=SC2086
"$socnav" evaluate --policy expert $nine --seeds 50 --out "$out/expert_with" --force > /dev/null
for f in episodes.csv random/episodes.csv; do
  echo "== $f: episodes that differ, per scenario"
  diff "$out/expert_without/$f" "$out/expert_with/$f" | grep '^<' | cut -d, -f2 | sort | uniq -c || true
done
