#!/usr/bin/env bash
# Start-up time of each socnav command: wall and CPU (user + system) milliseconds per
# start, the median of N runs (default 20), and the number of shared objects the loader
# mapped. A command's own work is left out by asking for its help, except for
# `scenarios`, which is quick. CPU time is the steadier figure on a shared machine.
#   bench/startup.sh [SOCNAV_BINARY] [RUNS]
set -euo pipefail

socnav=${1:-build/apps/socnav/socnav}
runs=${2:-20}
commands=("--help" "--version" "scenarios" "simulate --help" "render --help" "collect --help" "dataset --help"
          "dataset info --help" "demo --help" "train-bc --help" "model info --help")

# the median of the numbers on stdin
median() { sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }

printf '%-22s %9s %9s %6s\n' command wall_ms cpu_ms libs
TIMEFORMAT='%R %U %S'
for args in "${commands[@]}"; do
  read -ra argv <<< "$args"
  samples=$(for ((i = 0; i < runs; i++)); do { time "$socnav" "${argv[@]}" > /dev/null 2>&1 || true; } 2>&1; done)
  wall=$(awk '{ print $1 * 1000 }' <<< "$samples" | median)
  cpu=$(awk '{ print ($2 + $3) * 1000 }' <<< "$samples" | median)
  # one "generating link map" per object mapped, in socnav and in socnav-learn when it runs
  libs=$(LD_DEBUG=files "$socnav" "${argv[@]}" 2>&1 > /dev/null | grep -c 'generating link map' || true)
  printf '%-22s %9.0f %9.0f %6d\n' "$args" "$wall" "$cpu" "$libs"
done
