#!/usr/bin/env bash
# The scaled pedestrian family (models/pedestrian_family/README.md):
#  - the committed decks and reports are what manikin-scale writes from h_ped50el.par now;
#  - each member reaches Table 5.1 (standing and seated height, shoulder breadth, knee
#    height within 2 %, weight within 0.5 %) as measured on the scaled model;
#  - each runs the e_ped50el impact (200 ms) to the end with an energy balance error of at
#    most 1 J in magnitude (below).
#   pedestrian_family_test.sh MANIKIN_SCALE MANIKIN_SIM SOURCE_DIR
scale=$1 sim=$2 src=$3
source "$src/tests/tools/tool_test_lib.sh"
cd "$src" || exit 1
expect 0 "make_family.sh" -- models/pedestrian_family/make_family.sh "$scale" "$tmp/family"
for m in h_ped3yel h_ped6yel h_ped05el h_ped95el; do
  for f in "${m}_usr.xml" "${m}_inc.xml"; do
    if ! cmp -s "$tmp/family/$f" "models/$f"; then
      echo "FAIL: models/$f differs from what manikin-scale writes now (run 'make family')"
      diff "models/$f" "$tmp/family/$f" | head -10; fails=$((fails + 1))
    fi
  done
  for f in "$m.scale.txt" "$m.scale.csv"; do
    if ! cmp -s "$tmp/family/$f" "models/pedestrian_family/$f"; then
      echo "FAIL: models/pedestrian_family/$f is out of date (run 'make family')"; fails=$((fails + 1))
    fi
  done
  # Table 5.1 as measured on the scaled model (report CSV: kind,name,reference,target,origin,measured,achieved,...)
  awk -F, -v m="$m" '
    $1 == "dimension" && ($2 == "stature" || $2 == "seated_height" || $2 == "shoulder_breadth" ||
                          $2 == "knee_height_sitting" || $2 == "weight") {
      tol = $2 == "weight" ? 0.005 : 0.02; d = $7 / $4 - 1; if (d < 0) d = -d
      if ($5 != "given" || d > tol) { printf "FAIL: %s %s: achieved %s, target %s (%s)\n", m, $2, $7, $4, $5; bad = 1 }
      n++ }
    END { if (n != 5) { printf "FAIL: %s: %d of the 5 Table 5.1 rows in the report\n", m, n; bad = 1 } exit bad }' \
    "$tmp/family/$m.scale.csv" || fails=$((fails + 1))
  # The impact with this pedestrian.
  (cd "$tmp/family" && "$sim" "${m}_e_ped50el.xml" -o "run_$m" >"$tmp/$m.log" 2>&1)
  rc=$?
  if [ "$rc" -ne 0 ]; then echo "FAIL: $m: the e_ped50el run exited $rc"; tail -5 "$tmp/$m.log"; fails=$((fails + 1)); continue; fi
  contains "$tmp/$m.log" "completed at t = 0.2 s" "$m run to the end"
  # The energy balance error, absolute: |error| <= 1 J. Euler's balance error is first order
  # in the step (e_ped50el: 0.24 J at 10 us, 0.12 J at 5 us) and round-off does not move it
  # measurably; the members have 0.10 J (6-year-old) to 0.43 J (large male) today, so 1 J
  # leaves room for a change of step or compiler flags but not for an element that creates
  # or loses a joule. With the same car at 32 km/h (34.8 kJ) 1 J is 2.9e-5 of the kinetic
  # energy, far below the 1 % of the work done at which the run itself warns. The bound
  # used to be relative, 1e-4 of the initial kinetic energy + 1 J (4.5 J), and signed: a
  # negative error of any size passed.
  awk -v m="$m" '/^energy \[J\]: kinetic/ { e0 = $4 + 0 }
       /^energy balance error:/ { err = $4 + 0; seen = 1 }
       END { a = err < 0 ? -err : err
             if (!seen || !(a <= 1.0)) { printf "FAIL: %s: energy balance error %s J (|error| <= 1 J) of %g J kinetic\n", m, seen ? err : "(none)", e0; exit 1 } }' \
    "$tmp/$m.log" || fails=$((fails + 1))
done
[ "$fails" -eq 0 ] && echo "pedestrian family: ok"
exit $((fails > 0))
