#!/usr/bin/env bash
# Runs each libFuzzer target for SECONDS on its corpus (the seeds in fuzz/corpus/TARGET,
# grown in BUILD/corpus/TARGET) and prints its last status line: executions, coverage
# (cov: edges, ft: features) and corpus size. A finding stops that target with its input
# saved as BUILD/crash-* (or leak-*, timeout-*) and the script exits 1.
# usage: fuzz/run.sh BUILD SECONDS TARGET...
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$1 seconds=$2
shift 2
status=0
export LSAN_OPTIONS="suppressions=$here/lsan.supp"
for target in "$@"; do
  corpus="$build/corpus/$target"
  mkdir -p "$corpus"
  log="$build/$target.log"
  (cd "$build" && "./fuzz/$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
     "corpus/$target" "$here/corpus/$target") > "$log" 2>&1
  code=$?
  echo "$target: $(grep -E '^#[0-9]+' "$log" | tail -1)"
  if [ $code -ne 0 ]; then
    echo "$target: FINDING (exit $code), see $log"
    status=1
  fi
done
exit $status
