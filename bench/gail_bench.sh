#!/usr/bin/env bash
# GAIL's seconds per iteration, split by part, for the shipped recipes and for the paper
# recipe as socnav first ran it (every layer trained by TRPO, the value network on the
# depth image: `policy.train: all`, `value.input: depth`), one after the other on this
# machine so that their ratios hold however busy it is. Each runs ITERATIONS iterations
# with one held-out evaluation, at the last; the means leave out iteration 1 (first-touch
# costs) and the last, and 300 iterations are projected with the evaluation every 10.
#   bench/gail_bench.sh [ITERATIONS] [RUN_FOLDER]
# RUN_FOLDER holds expert.h5 and bc/best.pt at paper resolution (default runs/quick, the
# main job's: `make demo`). With SOCNAV_BEFORE=<an older socnav> and BEFORE_CONFIG=<its
# gail_paper.yaml> that build runs first, in the same way, as the column "before".
set -euo pipefail

iterations=${1:-8}
run=${2:-runs/quick}
socnav=${SOCNAV:-build/apps/socnav/socnav}
out=${BENCH_OUT:-build/bench/gail}
for f in "$run/expert.h5" "$run/bc/best.pt"; do
  [ -f "$f" ] || { echo "gail_bench: $f is missing: run make demo first, or name a run folder" >&2; exit 2; }
done
mkdir -p "$out"
short() { sed -e "s/^iterations: .*/iterations: $iterations/" -e "s/^  every: .*/  every: $iterations/" "$@"; }
short configs/train/gail_paper.yaml | sed -e "s/^  train: head/  train: all/" -e "s/^  input: bc_features.*/  input: depth/" \
  > "$out/paper_all_layers.yaml"
short configs/train/gail_paper.yaml > "$out/gail_paper.yaml"
short configs/train/gail_socnav.yaml > "$out/gail_socnav.yaml"

names=(paper_all_layers gail_paper gail_socnav)
train() {  # name, the socnav to run
  echo "gail_bench: $1 ..." >&2
  "$2" train-gail --config "$out/$1.yaml" --bc "$run/bc/best.pt" --data "$run/expert.h5" --out "$out/$1" \
    --force > "$out/$1.log" 2>&1 || { cat "$out/$1.log" >&2; exit 1; }
}
if [ -n "${SOCNAV_BEFORE:-}" ]; then
  short "$BEFORE_CONFIG" > "$out/before.yaml"
  train before "$SOCNAV_BEFORE"
  names=(before "${names[@]}")
fi
for name in "${names[@]}"; do
  [ "$name" = before ] || train "$name" "$socnav"
done

/usr/bin/python3 - "$out" "$iterations" "${names[@]}" <<'PY'
import csv, sys
out, n, names = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
parts = [("sampling", "sampling_s"), ("features", "features_s"), ("critic", "critic_s"), ("TRPO", "trpo_s"),
         ("  gradient", "trpo_gradient_s"), ("  FVP+CG", "trpo_fvp_s"), ("  line search", "trpo_line_search_s"),
         ("value", "value_s"), ("iteration", "total_s")]
cols = {}
for name in names:
    rows = list(csv.DictReader(open(f"{out}/{name}/metrics.csv")))
    mid = [r for r in rows if 1 < int(r["iteration"]) < n]
    m = lambda k: sum(float(r.get(k) or 0) for r in mid) / len(mid)
    c = {label: m(key) for label, key in parts}
    c["evaluation"] = float(rows[-1]["total_s"]) - c["iteration"]
    c["pairs"] = m("samples")
    c["300 iterations, min"] = (300 * c["iteration"] + 30 * c["evaluation"]) / 60
    cols[name] = c
print("| seconds per iteration | " + " | ".join(names) + " |")
print("| --- |" + " --- |" * len(names))
for label in [p[0] for p in parts] + ["evaluation", "pairs", "300 iterations, min"]:
    print(f"| {label} | " + " | ".join(f"{cols[x][label]:.2f}" for x in names) + " |")
base = cols[names[0]]["iteration"]
print("| speed-up per iteration | " + " | ".join(f"{base / cols[x]['iteration']:.1f}x" for x in names) + " |")
PY
