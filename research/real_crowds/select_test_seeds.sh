#!/usr/bin/env bash
# The real-crowd scenarios' test seeds: for each scene, seeds base+1, base+2, ... in turn,
# kept when the social-force expert, in both modes (reactive and replay), reaches the goal
# and meets someone (comes within 3 m, as every scenario's test episodes must), until ten
# are kept. Only the expert chooses (never a learned policy). The seeds it rejects are
# counted: windows the expert could not cross, or where nobody came near.
# Usage: SOCNAV=build/apps/socnav/socnav research/real_crowds/select_test_seeds.sh
set -euo pipefail
socnav=${SOCNAV:-build/apps/socnav/socnav}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# scenario seed -> "ENDING MIN_DIST_M" of the expert's episode
episode() {
  "$socnav" simulate --scenario "$1" --seed "$2" --out "$tmp/t.json" --force 2>&1 |
    sed -n 's/.* seed [0-9]*: \([a-z_]*\) after .* min-dist \([0-9.inf]*\) m.*/\1 \2/p' | head -1
}
kept_episode() { [ "$1" = reached_goal ] && awk -v d="$2" 'BEGIN { exit !(d < 3.0) }'; }
for scene in eth:21000 hotel:22000 zara1:23000 univ:24000; do
  name=${scene%%:*} base=${scene##*:}
  kept=() tried=0 failed_reactive=0 failed_replay=0 apart=0
  while [ ${#kept[@]} -lt 10 ]; do
    seed=$((base + ++tried))
    read -r reactive reactive_m <<< "$(episode "crowd_$name" "$seed")"
    read -r replay replay_m <<< "$(episode "crowd_${name}_replay" "$seed")"
    [ "$reactive" = reached_goal ] || failed_reactive=$((failed_reactive + 1))
    [ "$replay" = reached_goal ] || failed_replay=$((failed_replay + 1))
    if kept_episode "$reactive" "$reactive_m" && kept_episode "$replay" "$replay_m"; then
      kept+=("$seed")
    elif [ "$reactive" = reached_goal ] && [ "$replay" = reached_goal ]; then
      apart=$((apart + 1))
    fi
  done
  echo "crowd_$name: tried $tried, expert failed $failed_reactive reactive, $failed_replay replay, met nobody in $apart; test_seeds: [$(IFS=,; echo "${kept[*]}" | sed 's/,/, /g')]"
done
