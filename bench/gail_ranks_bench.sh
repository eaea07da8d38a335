#!/usr/bin/env bash
# GAIL's per-iteration time across MPI ranks: the paper preset (gail_paper) for a few
# iterations on 1 process x 1 thread, 1 process x 2 threads and 2 ranks x 1 thread, split
# into sampling (simulation, rendering, the policy), communication (MPI calls, waiting for
# the slower rank included) and update (critic, TRPO, value fit). The means leave out
# iteration 1 (first-touch costs); the held-out evaluation is off (every: 1000).
#   bench/gail_ranks_bench.sh [ITERATIONS] [RUN_FOLDER]
# RUN_FOLDER holds expert.h5 and bc/best.pt at paper resolution (default runs/quick, the
# main job's: `make demo`).
set -euo pipefail

iterations=${1:-6}
run=${2:-runs/quick}
socnav=${SOCNAV:-build/apps/socnav/socnav}
mpiexec=${MPIEXEC:-mpiexec}
out=${BENCH_OUT:-build/bench/gail_ranks}
for f in "$run/expert.h5" "$run/bc/best.pt"; do
  [ -f "$f" ] || { echo "gail_ranks_bench: $f is missing: run make demo first, or name a run folder" >&2; exit 2; }
done
mkdir -p "$out"
sed -e "s/^iterations: .*/iterations: $iterations/" -e "s/^  every: .*/  every: 1000/" \
  configs/train/gail_paper.yaml > "$out/gail_bench.yaml"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

train() {  # name, then the command's prefix
  local name=$1; shift
  echo "gail_ranks_bench: $name ..." >&2
  "$@" "$socnav" train-gail --config "$out/gail_bench.yaml" --bc "$run/bc/best.pt" --data "$run/expert.h5" \
    --out "$out/$name" --force --threads "$threads" > "$out/$name.log" 2>&1 || { cat "$out/$name.log" >&2; exit 1; }
}
threads=1 train "1x1"
threads=2 train "1x2"
threads=1 train "2x1" "$mpiexec" -n 2 --oversubscribe

/usr/bin/python3 - "$out" <<'PY'
import csv, sys
out = sys.argv[1]
def means(name):
    rows = [r for r in csv.DictReader(open(f"{out}/{name}/metrics.csv")) if int(r["iteration"]) > 1]
    m = lambda k: sum(float(r[k] or 0) for r in rows) / len(rows)
    comm = m("sampling_communication_s") + m("update_communication_s")
    sampling = m("sampling_s") - m("sampling_communication_s")
    update = m("critic_s") + m("trpo_s") + m("value_s") - m("update_communication_s")
    return len(rows), m("samples"), sampling, comm, update, m("total_s")
print(f"{'ranks x threads':<16}{'iters':>6}{'pairs':>7}{'sampling s':>12}{'comm s':>9}{'update s':>10}{'total s':>9}{'ms/pair':>9}{'speed-up':>9}")
base = None
for name in ["1x1", "1x2", "2x1"]:
    n, pairs, s, c, u, t = means(name)
    base = base or t
    print(f"{name:<16}{n:>6}{pairs:>7.0f}{s:>12.2f}{c:>9.2f}{u:>10.2f}{t:>9.2f}{1000 * t / pairs:>9.2f}{base / t:>9.2f}")
PY
