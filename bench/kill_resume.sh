#!/usr/bin/env bash
# The long version of CollectCli.KilledAtRandomMomentsOrAfterAnyWrite... (issue 36): CYCLES
# collections (default 100), each SIGKILLed at a random moment within an uninterrupted
# run's time or ended by the fault-injection hook after a random write or sync
# (SOCNAV_FAULT_AFTER_WRITES), then resumed; every result is compared, column by column,
# with the uninterrupted data set. Prints one line per cycle and the count that differed.
# usage: bench/kill_resume.sh [WORK_DIR]   (SOCNAV: the binary, CYCLES, SEED)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
socnav=${SOCNAV:-$here/../build/apps/socnav/socnav}
work=${1:-$(mktemp -d)}
cycles=${CYCLES:-100}
RANDOM=${SEED:-1}
mkdir -p "$work"
cat > "$work/kill.yaml" <<YAML
scenarios: [passing, group_crossing]
seed: 3
pairs: 2000
eval_pairs: 200
eval_every_episodes: 2
record_every_steps: 1
pedestrian_perspectives: 1
threads: 2
YAML
start=$(date +%s%N)
"$socnav" collect --config "$work/kill.yaml" --out "$work/whole.h5" --force > /dev/null
whole_ms=$(( ($(date +%s%N) - start) / 1000000 ))
echo "uninterrupted: ${whole_ms} ms"
compare() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
bad = [k for k in a if isinstance(a[k], h5py.Dataset) and not np.array_equal(a[k][...], b[k][...])]
print("same" if not bad and set(a) == set(b) else "DIFFERENT: " + ", ".join(bad or ["datasets"]))
PY
}
differed=0
for ((cycle = 1; cycle <= cycles; ++cycle)); do
  rm -f "$work/killed.h5" "$work/killed.h5.partial" "$work/killed.h5.journal"
  args=(collect --config "$work/kill.yaml" --out "$work/killed.h5")
  if ((cycle % 2)); then
    ms=$(( 50 + RANDOM % (whole_ms > 50 ? whole_ms : 50) ))
    "$socnav" "${args[@]}" > /dev/null 2>&1 & pid=$!
    sleep "$(printf '%d.%03d' $((ms / 1000)) $((ms % 1000)))"
    kill -KILL "$pid" 2> /dev/null || true
    wait "$pid" 2> /dev/null || true
    how="SIGKILL after ${ms} ms"
  else
    n=$(( 2 + RANDOM % 200 ))
    SOCNAV_FAULT_AFTER_WRITES=$n "$socnav" "${args[@]}" > /dev/null 2>&1 || true
    how="ended after write ${n}"
  fi
  if [[ ! -e "$work/killed.h5" ]]; then
    if [[ -e "$work/killed.h5.partial" ]]; then "$socnav" "${args[@]}" --resume > /dev/null; else "$socnav" "${args[@]}" --force > /dev/null; fi
  fi
  result=$(compare "$work/whole.h5" "$work/killed.h5")
  [[ $result == same ]] || differed=$((differed + 1))
  echo "cycle $cycle: $how: $result"
done
echo "$differed of $cycles resumes differed from the uninterrupted data set"
