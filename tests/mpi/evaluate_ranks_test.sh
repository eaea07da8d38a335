#!/bin/sh
# socnav evaluate on 2 MPI ranks of 1 thread writes what 1 process of 2 threads writes,
# byte for byte; a command that does not span ranks is refused; a rank that fails ends
# the run instead of leaving the other waiting.
# usage: evaluate_ranks_test.sh SOCNAV MPIEXEC FOLDER
set -u
socnav=$1 mpiexec=$2 dir=$3
ranks="$mpiexec -n 2 --oversubscribe"
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$dir" && mkdir -p "$dir" || exit 1
policies="--policy expert --policy straight --scenario passing --scenario group_crossing --seeds 3"

"$socnav" evaluate $policies --threads 2 --out "$dir/alone" > "$dir/alone.log" 2>&1 || { cat "$dir/alone.log"; fail "evaluate alone"; }
$ranks "$socnav" evaluate $policies --threads 1 --out "$dir/ranks" > "$dir/ranks.log" 2>&1 || { cat "$dir/ranks.log"; fail "evaluate on 2 ranks"; }
grep -q "on 2 ranks x 1 threads" "$dir/ranks.log" || { cat "$dir/ranks.log"; fail "the log does not say it ran on 2 ranks"; }
# the same files, the same bytes (the figures included)
diff -r "$dir/alone" "$dir/ranks" || fail "2 ranks wrote other files than 1 process"
test -s "$dir/ranks/episodes.csv" && test -s "$dir/ranks/random/episodes.csv" || fail "no episodes.csv"
echo "ok: evaluate on 2 ranks = 1 process ($(wc -l < "$dir/ranks/episodes.csv") + $(wc -l < "$dir/ranks/random/episodes.csv") CSV lines, $(find "$dir/ranks" -type f | wc -l) files)"

out=$($ranks "$socnav" simulate --scenario passing --out "$dir/sim" 2>&1)
code=$?
[ $code -eq 2 ] || { echo "$out"; fail "simulate under mpirun: exit $code, not 2"; }
echo "$out" | grep -q "runs on one process" || { echo "$out"; fail "no reason given for the refusal"; }
echo "ok: simulate under mpirun is refused"

start=$(date +%s)
out=$($ranks "$socnav" evaluate --policy "$dir/missing.pt" --out "$dir/bad" 2>&1)
code=$?
[ $code -ne 0 ] || fail "evaluating a missing checkpoint on 2 ranks succeeded"
echo "$out" | grep -q "missing.pt" || { echo "$out"; fail "the error does not name the file"; }
echo "ok: a failing run on 2 ranks ends (exit $code) in $(( $(date +%s) - start )) s"
rm -rf "$dir"
