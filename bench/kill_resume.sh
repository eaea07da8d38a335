#!/usr/bin/env bash
# The long versions of the kill-and-resume tests (issue 36). Each command is SIGKILLed at
# random moments within an uninterrupted run's time (collect also ended by the
# fault-injection hook after a random write or sync, SOCNAV_FAULT_AFTER_WRITES), then
# resumed or rerun as its error says; every result is compared with the uninterrupted
# run's (collect: every data set column; train-bc, train-gail: metrics.csv; evaluate and
# pipeline: the episodes and the files written). The cycles are the tests' own, run
# CYCLES times (default 100) instead of make test's few.
# usage: bench/kill_resume.sh [COMMAND...]   COMMAND: collect train evaluate pipeline (default all)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
tests=${SOCNAV_TESTS:-$here/../build/tests/app_test}
cycles=${CYCLES:-100}
declare -A filter=(
  [collect]='CollectCli.KilledAtRandomMoments*'
  [train]='FullDiskResume.TrainBcAndTrainGailKilledAtRandomMoments*'
  [evaluate]='EvaluateCli.KilledAtRandomMoments*'
  [pipeline]='PipelineStages.KilledAtRandomMoments*')
commands=("$@")
((${#commands[@]})) || commands=(collect train evaluate pipeline)
status=0
for c in "${commands[@]}"; do
  [[ -n ${filter[$c]:-} ]] || { echo "kill_resume.sh: no such command '$c' (collect, train, evaluate, pipeline)" >&2; exit 2; }
  log=$(mktemp)
  start=$(date +%s)
  if SOCNAV_KILL_CYCLES=$cycles "$tests" --gtest_filter="${filter[$c]}" > "$log" 2>&1; then result=passed; else result=FAILED; status=1; fi
  # a failing cycle's messages carry its SCOPED_TRACE, "... cycle N"
  failed=$({ grep -o 'cycle [0-9]*$' "$log" || true; } | sort -u | wc -l)
  echo "$c: $cycles cycles a command, $failed differed, $result ($(( $(date +%s) - start )) s)"
  [[ $result == passed ]] || tail -n 40 "$log"
  rm -f "$log"
done
exit $status
