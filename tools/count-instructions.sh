#!/usr/bin/env bash
# The cost of a run in instructions, which do not drift with the machine's load as wall
# times do (this VM has no hardware counters, so `perf stat -e instructions` is not
# available): callgrind counts them in a Release build without -march=native (valgrind
# 3.19 stops on the native build's instructions). For comparing two versions of the solver
# lever by lever, where a gain of 1-2 % is below the wall clock's drift (docs/performance.md).
#   count-instructions.sh [BUILD_DIR] [END_TIME] [DECK]      (make bench-count)
# BUILD_DIR (default build/count) is configured and built here; END_TIME (default 0.02 s)
# shortens the run through manikin-sim --end; DECK defaults to models/e_ped50el.xml.
# Prints the instructions of the whole process, of the run loop per step, and per phase of
# the step (inclusive), and leaves callgrind's file in BUILD_DIR/callgrind.out (the build
# has debug information, so `callgrind_annotate --auto=yes` shows the counts by line).
set -euo pipefail
build=${1:-build/count}
end=${2:-0.02}
deck=${3:-models/e_ped50el.xml}

command -v valgrind >/dev/null && command -v callgrind_annotate >/dev/null ||
  tools/install-deps.sh --count
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DMANIKIN_NATIVE=OFF -DCMAKE_CXX_FLAGS=-g \
  -DMANIKIN_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j"${JOBS:-2}" --target manikin-sim >/dev/null

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
valgrind --tool=callgrind --callgrind-out-file="$build/callgrind.out" \
  "$build/tools/manikin-sim" "$deck" --end "$end" -o "$out/run" -I models --quiet \
  2>"$out/valgrind.log" || {
  echo "count-instructions: the run under callgrind failed:" >&2
  tail -20 "$out/valgrind.log" >&2
  exit 1
}
steps=$(sed -n 's/^steps: \([0-9]*\),.*/\1/p' "$out"/run/*.log)
[ -n "$steps" ] && [ "$steps" -gt 0 ] || {
  echo "count-instructions: no steps in the run's log" >&2
  exit 1
}

# Inclusive counts of the step's phases (each function's own and its callees').
callgrind_annotate --inclusive=yes "$build/callgrind.out" 2>/dev/null >"$out/annotate.txt"
total=$(sed -n 's/^ *\([0-9,]*\) *(100.0%) *PROGRAM TOTALS.*/\1/p' "$out/annotate.txt" | tr -d ,)
python3 - "$out/annotate.txt" "$total" "$steps" "$deck" "$end" <<'EOF'
import re, sys
path, total, steps, deck, end = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4], sys.argv[5]
incl = {}
for line in open(path, errors="replace"):
    # "  N (pct%)  file:function(arguments) [object]"
    m = re.match(r"\s*([\d,]+)\s+\(\s*[\d.]+%\)\s+[^:]*:(.*?)\s+\[[^\]]*\]\s*$", line)
    if not m:
        continue
    name = m.group(2).strip()
    incl[name] = max(incl.get(name, 0), int(m.group(1).replace(",", "")))
def find(key):
    return max((v for k, v in incl.items() if key in k), default=0)
phases = [
    ("compiling the deck", "manikin::sim::CompileDeckFile("),
    ("the run (RunSimulation)", "manikin::sim::RunSimulation("),
    ("  CalcDynamics", "manikin::sim::CalcDynamics("),
    ("    ForwardKinematics", "manikin::sim::ForwardKinematics("),
    ("    CalcRestraintLoads", "manikin::sim::CalcRestraintLoads("),
    ("    CalcContactLoads", "manikin::sim::CalcContactLoads("),
    ("    ForwardDynamics", "manikin::sim::ForwardDynamics("),
    ("    CalcSensors", "manikin::sim::CalcSensors("),
    ("  FinishStep", "manikin::sim::FinishStep"),
    ("  filtering and criteria", "Recording::PostProcess"),
    ("  time-history rows (all)", "TimeHistoryWriter::Append"),
]
per_step = {"  CalcDynamics", "    ForwardKinematics", "    CalcRestraintLoads",
            "    CalcContactLoads", "    ForwardDynamics", "    CalcSensors", "  FinishStep"}
print(f"count-instructions: {deck} to t = {end} s, {steps} steps, Release without -march=native")
print(f"  {'whole process':28s} {total:>15,d}")
for label, key in phases:
    n = find(key)
    tail = f"  {n / steps:>10,.0f} per step" if label in per_step else ""
    print(f"  {label:28s} {n:>15,d}{tail}")
EOF
