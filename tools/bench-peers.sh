#!/usr/bin/env bash
# Manikin against its peer, MuJoCo 2.2.2 (Debian libmujoco-dev), on the car-pedestrian impact
# e_ped50el (make bench-peers; docs/performance.md says how to read the figures).
#   bench-peers.sh BUILD_DIR [PEER_DIR] [ROUNDS]
# PEER_DIR holds the peer's builder to_mjcf.py and runner mjbench.c (default
# ../shared/bench/peers/ped50el beside the checkout; MANIKIN_PEERS overrides it). It is not
# part of this repository: bench/peers/build_peer.py runs it on this checkout's generators.
#
# Each round runs, one after the other (interleaved, so that the machine's drift reaches all
# of them alike):
#   manikin   manikin-sim models/e_ped50el.xml, 200 ms at 1e-5 s with every output: the
#             process's wall time (compile, run, outputs, criteria) and the run's own
#   mujoco    mjbench ped50el_pairs.xml: the same model and contact pairs, 20,000 steps at
#             1e-5 s (mj_step only: no loading, no output)
#   mujoco4   the same at 1e-4 s, MuJoCo's largest stable step for this model (2,000 steps)
# and prints the minimum over the rounds of each, and the ratios.
set -euo pipefail
build=${1:-build/release}
peers=${2:-${MANIKIN_PEERS:-../shared/bench/peers/ped50el}}
rounds=${3:-3}
out="$build/../peers"
sim="$build/tools/manikin-sim"

for f in to_mjcf.py mjbench.c; do
  if [ ! -f "$peers/$f" ]; then
    echo "bench-peers: $peers/$f: no such file: the MuJoCo peer of e_ped50el is not in this repository; give its folder (make bench-peers PEERS=DIR, or MANIKIN_PEERS=DIR)" >&2
    exit 1
  fi
done
tools/install-deps.sh --peers
mkdir -p "$out"
gcc -O2 -o "$out/mjbench" "$peers/mjbench.c" -lmujoco -lm
python3 bench/peers/build_peer.py "$peers" --repo . --out "$out" --probe "$out/mjbench" |
  sed 's/^/bench-peers: /'
# MuJoCo at its own largest stable step: the same model, timestep 1e-4 s.
sed 's/timestep="1e-5"/timestep="1e-4"/' "$out/ped50el_pairs.xml" >"$out/ped50el_pairs_dt1e-4.xml"
grep -q 'timestep="1e-4"' "$out/ped50el_pairs_dt1e-4.xml" || {
  echo "bench-peers: $out/ped50el_pairs.xml: no timestep=\"1e-5\" to change" >&2
  exit 1
}

now() { date +%s.%N; }
min() { printf '%s\n' "$@" | sort -g | head -1; }
calc() { awk "BEGIN { printf \"%.6f\", $1 }"; }
man_wall=() man_run=() mj=() mj4=()
for r in $(seq 1 "$rounds"); do
  t0=$(now)
  "$sim" models/e_ped50el.xml -o "$out/e_ped50el" --quiet
  t1=$(now)
  man_wall+=("$(calc "$t1 - $t0")")
  man_run+=("$(sed -n 's/^steps: [0-9]*, wall time \([0-9.]*\) s.*/\1/p' "$out/e_ped50el/e_ped50el.log")")
  mj+=("$("$out/mjbench" "$out/ped50el_pairs.xml" 20000 0 | sed -n 's/.*stepping wall \([0-9.]*\) s.*/\1/p')")
  mj4+=("$("$out/mjbench" "$out/ped50el_pairs_dt1e-4.xml" 2000 0 | sed -n 's/.*stepping wall \([0-9.]*\) s.*/\1/p')")
  echo "bench-peers: round $r: manikin ${man_wall[-1]} s (run ${man_run[-1]} s), mujoco ${mj[-1]} s, mujoco at 1e-4 s ${mj4[-1]} s"
done
mw=$(min "${man_wall[@]}") mr=$(min "${man_run[@]}") m=$(min "${mj[@]}") m4=$(min "${mj4[@]}")
echo "bench-peers: minimum of $rounds interleaved rounds, e_ped50el 200 ms:"
printf '  manikin-sim at 1e-5 s, whole process      %7.3f s\n' "$mw"
printf '  manikin-sim at 1e-5 s, run loop           %7.3f s  (%.1f us per step)\n' "$mr" "$(calc "$mr * 1e6 / 20000")"
printf '  MuJoCo at 1e-5 s, mj_step                 %7.3f s  (%.1f us per step)\n' "$m" "$(calc "$m * 1e6 / 20000")"
printf '  MuJoCo at 1e-4 s, mj_step                 %7.3f s  (%.1f us per step)\n' "$m4" "$(calc "$m4 * 1e6 / 2000")"
printf '  ratio MuJoCo / manikin at 1e-5 s: %.1f (whole process), %.1f (run loop)\n' \
  "$(calc "$m / $mw")" "$(calc "$m / $mr")"
printf '  ratio MuJoCo at 1e-4 s / manikin at 1e-5 s (whole process): %.2f\n' "$(calc "$m4 / $mw")"

# Peak memory of the impact run (GNU time), and of a run a quarter as long: the state and the
# work space are sized before the first step, so the two differ only by what the output
# buffers hold (the time histories are written at the end, the kinematics as they come).
rss() { /usr/bin/time -f '%M' "$sim" models/e_ped50el.xml -o "$out/e_ped50el_mem" --quiet "$@" 2>&1 >/dev/null | tail -1; }
full=$(rss) quarter=$(rss --end 0.05)
echo "bench-peers: peak resident memory of manikin-sim e_ped50el: $full KiB for 200 ms, $quarter KiB for 50 ms"
