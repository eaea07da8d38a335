#!/usr/bin/env bash
# Where a fresh build's compile time goes: configures a build folder of its own (ccache
# off, as on a fresh clone), builds everything with -j JOBS, and prints the wall clock,
# the compiler seconds summed, the share of the translation units that include LibTorch,
# and the slowest units.
# usage: bench/build_time.sh [BUILD_DIR] [JOBS]     (default /tmp/socnav_build_time, 2)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-/tmp/socnav_build_time}
jobs=${2:-2}
rm -rf "$build"
mkdir -p "$build"
log="$build/compile_times.tsv"
launcher="$build/timed_compile.sh"
cat > "$launcher" <<'LAUNCHER'
#!/usr/bin/env bash
# runs one compiler command and appends "seconds <tab> source" to $SOCNAV_COMPILE_LOG
start=$(date +%s%N)
"$@"
status=$?
end=$(date +%s%N)
source=""
for ((i = 1; i <= $#; i++)); do [ "${!i}" = "-c" ] && { j=$((i + 1)); source=${!j}; }; done
[ -n "$source" ] && printf '%s\t%s\n' "$(( (end - start) / 1000000 ))" "$source" >> "$SOCNAV_COMPILE_LOG"
exit $status
LAUNCHER
chmod +x "$launcher"
: > "$log"
# CCACHE_PROGRAM is the launcher CMakeLists.txt puts in front of the compiler
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCCACHE_PROGRAM="$launcher" > "$build/configure.log"
start=$(date +%s)
SOCNAV_COMPILE_LOG="$log" cmake --build "$build" -j "$jobs" > "$build/build.log"
wall=$(( $(date +%s) - start ))
python3 - "$log" "$wall" "$jobs" <<'PY'
import re, sys
rows = [l.rstrip("\n").split("\t") for l in open(sys.argv[1]) if "\t" in l]
rows = [(float(ms) / 1000, f) for ms, f in rows]
wall, jobs = int(sys.argv[2]), int(sys.argv[3])
total = sum(s for s, _ in rows)
def torch_unit(path):
    try:
        text = open(path).read()
    except OSError:
        return False
    # a unity unit (CMake's, socnav_unity_group) is the sources it includes
    if path.endswith(".cxx"):
        return any(torch_unit(p) for p in re.findall(r'#include "(/[^"]+)"', text))
    return "torch" in text or re.search(r'#include "socnav/(learn|gail)/', text) is not None
torch = sum(s for s, f in rows if torch_unit(f))
print(f"build wall clock {wall // 60} min {wall % 60:02d} s with -j {jobs}; {len(rows)} translation units, "
      f"{total / 60:.1f} compiler-minutes")
print(f"units that include LibTorch or a learn/gail header: {100 * torch / total:.0f}% of the compiler time")
print("slowest units:")
for s, f in sorted(rows, reverse=True)[:15]:
    print(f"  {s:6.1f} s  {f}")
PY
