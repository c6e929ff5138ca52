# The pinned results of the pedestrian impact e_ped50el (sourced by e_ped50el_run_test.sh
# and settling_test.sh; needs a failure count $fails).
#   pin_e_ped50el WORKFLOW RUN_DIR SUMMARY_FILE
# WORKFLOW is `direct` (models/e_ped50el.xml run as written: the pedestrian in the deck's
# standing posture) or `settled` (the same deck after tools/settle.sh's settling run and
# manikin-jntpos: the workflow of `make demo`, whose figures docs/models/h_ped50el.md quotes).
# RUN_DIR holds the run, SUMMARY_FILE what models/e_ped50el/summary.py printed for it.
#
# Each value must lie in a band around the figure measured on this build (Release, GCC 12,
# -march=native without AVX-512, 2026-12-19), measured by running variants of both decks:
#
#   what moves it (direct/settled) HIC          t1, t2     head      WAD       fractures   energy err
#   -march=native off (x86-64)     4e-15, 2e-12 relative; every other printed digit the same
#   CarSpeed off in its 10th or 16th digit: no printed digit moves
#   half the step (10 -> 5 us)     -0.06/-0.10 %  0        0         0         <= 5 us     0.24 -> 0.12 J
#   CarSpeed 1 % up (8.98 m/s)     +9.5/+12 %   1.7-2.3 ms 1.8/1.7 ms 0.00/0.05 m 0.24-0.53 ms +0.02 J
#   CarSpeed 1 % down (8.80 m/s)   -8.4/-11 %   1.6-2.3 ms 1.6/1.8 ms 0.01 m   0.24-0.52 ms -0.02 J
#   33 instead of 32 km/h          +24/+26 %    5-7 ms     5.2/5.8 ms 0.06 m   0.7-1.7 ms  +0.06 J
#
# So the run is not chaotic at round-off level, and a step or compiler change moves it far
# less than a 1 % change of the impact does. The bands:
#
#   HIC   +-2 %      20 times what halving the step does, a fifth of a 1 % speed change
#   t1,t2 +-0.2 ms   two samples of the 0.1 ms output grid that the CFC 1000 filter and HIC
#                    read; a 1 % speed change moves them sixteen or more
#   head  +-0.3 ms   the first output time (0.1 ms grid) at which the head's contact with
#                    the car passes 100 N; three samples, a fifth of a 1 % speed change
#   part  exactly    the windscreen (at 33 km/h the settled head lands on the bonnet first)
#   WAD   +-0.02 m   summary.py prints it to 0.01 m; only a changed landing moves it more
#   fracture +-0.1 ms  exactly these joints, each by name (two of them 0.07 ms apart may
#                    swap order, as at 31 km/h), within ten integration steps; halving the
#                    step moves them at most 5 us, a 1 % speed change 0.24 ms or more
#   |energy balance error| <= 0.5 J   Euler's error is first order in the step (0.24 J at
#                    10 us, 0.12 J at 5 us): twice today's, 1.4e-5 of the 34.8 kJ in play
#
# A result outside its band is a changed result: either a bug, or a deliberate change of the
# model or solver, after which the figures here and in docs/models/h_ped50el.md are re-measured
# together (the table above says what to expect of a step or flag change).

# pin_near WHAT VALUE WANT TOL UNIT: VALUE within TOL of WANT (TOL may end in %)
pin_near() {
  awk -v x="$2" -v w="$3" -v t="$4" 'BEGIN {
      if (t ~ /%$/) { t = substr(t, 1, length(t) - 1) / 100 * (w < 0 ? -w : w) }
      d = x - w; if (d < 0) d = -d
      exit !(x != "" && x == x + 0 && d <= t * (1 + 1e-9)) }' ||
    { echo "FAIL: $1: ${2:-(none)}${5:+ $5}, pinned at $3 +- $4${5:+ $5}"; fails=$((fails + 1)); }
}

pin_e_ped50el() {
  local workflow=$1 run=$2 summary=$3
  local hic t1 t2 head part wad joints
  case "$workflow" in
    direct)  hic=672.89 t1=0.1692 t2=0.1784 head=168.9 part=windscreen wad=2.08
             joints="LegLow2LCL_jnt@0.01648 LegLow2LCR_jnt@0.0386 LegUp3LCL_jnt@0.03872" ;;
    settled) hic=720.47 t1=0.1691 t2=0.1774 head=168.7 part=windscreen wad=2.07
             joints="LegLow2LCL_jnt@0.01664 LegLow2LCR_jnt@0.03817 LegUp3LCL_jnt@0.03824" ;;
    *) echo "FAIL: pin_e_ped50el: unknown workflow '$workflow'"; fails=$((fails + 1)); return ;;
  esac
  local peak=("$run"/*.peak.csv) log=("$run"/*.log)
  # HIC and its interval, from the PEAK file (round-trip precision)
  local row
  row=$(awk -F, '$1 == "HIC_inj" { print $3, $5, $6 }' "${peak[0]}" 2>/dev/null)
  read -r got_hic got_t1 got_t2 <<<"$row"
  pin_near "$workflow: HIC_inj" "$got_hic" "$hic" 2% ""
  pin_near "$workflow: HIC_inj t1" "$got_t1" "$t1" 0.0002 s
  pin_near "$workflow: HIC_inj t2" "$got_t2" "$t2" 0.0002 s
  # the head impact and the wrap-around distance, from the summary
  local got_head got_part got_wad
  got_head=$(awk '/^head impact: [0-9.]+ ms on the / { print $3 }' "$summary")
  got_part=$(awk '/^head impact: [0-9.]+ ms on the / { print $7 }' "$summary")
  got_wad=$(awk '/^  wrap-around distance / { print $3 }' "$summary")
  pin_near "$workflow: head impact time" "$got_head" "$head" 0.3 ms
  [ "$got_part" = "$part" ] || { echo "FAIL: $workflow: the head strikes the '${got_part:-(nothing)}', pinned: the $part"; fails=$((fails + 1)); }
  pin_near "$workflow: wrap-around distance" "$got_wad" "$wad" 0.02 m
  # the fractures: exactly these joints, each at its time (the run log's last summary line)
  local released want name t got_t
  released=$(awk '/^released joints:/ { r = $0 } END { print r }' "${log[0]}")
  local count=${released#released joints: }
  count=${count%% *}
  want=$(wc -w <<<"$joints")
  [ "$count" = "$want" ] || { echo "FAIL: $workflow: '$released', pinned: $want joints ($joints)"; fails=$((fails + 1)); }
  for want in $joints; do
    name=${want%@*} t=${want#*@}
    got_t=$(tr ' ' '\n' <<<"$released" | awk -F@ -v n="$name" '$1 == n { print $2 }')
    pin_near "$workflow: $name released at" "$got_t" "$t" 0.0001 s
  done
  # the energy balance error, absolute
  local err
  err=$(awk '/^energy balance error:/ { e = $4; if (e < 0) e = -e; print e }' "${log[0]}")
  pin_near "$workflow: |energy balance error|" "$err" 0 0.5 J
}
