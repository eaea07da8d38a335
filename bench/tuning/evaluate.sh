#!/usr/bin/env bash
# Evaluates policies on the tuning variants (bench/tuning/scenarios, never the test
# scenarios) beside BC and the expert, and prints their tuning score (score.py).
# usage: bench/tuning/evaluate.sh OUT_DIR BC_CHECKPOINT POLICY... (checkpoints)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
socnav=${SOCNAV:-$here/../../build/apps/socnav/socnav}
out=$1 bc=$2
shift 2
args=(--policy "$bc")
for p in "$@"; do args+=(--policy "$p"); done
scenarios=()
for f in "$here"/scenarios/*.yaml; do scenarios+=(--scenario "$f"); done
"$socnav" evaluate "${args[@]}" --policy expert "${scenarios[@]}" --seeds "${SEEDS:-20}" --out "$out" --force > "$out.log" 2>&1
python3 "$here/score.py" "$out"
