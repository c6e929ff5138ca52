#!/usr/bin/env bash
# Model test (issues 4, 5, 14): the example e_ped50el runs to its end time without instability
# or stability warnings, and its summary finds the textbook sequence: legs on the bumper, the
# pelvis on the bonnet edge, the thorax or shoulder on the car, the head on the bonnet or
# windscreen. Its HIC with the interval, head impact time and part, wrap-around distance,
# fracture times and energy balance error are pinned within the bands of e_ped50el_pins.sh.
# usage: e_ped50el_run_test.sh path/to/manikin-sim source_dir
set -u
sim=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

"$sim" "$src/models/e_ped50el.xml" -o "$tmp/run" --quiet 2>"$tmp/err"
rc=$?
[ "$rc" -eq 0 ] || { fail "manikin-sim exit $rc"; sed 's/^/  | /' "$tmp/err"; }
grep -q "completed at t = 0.2 s" "$tmp/run/e_ped50el.log" || fail "the run did not reach 0.2 s"
if grep -qi "stability\|too stiff" "$tmp/err" "$tmp/run/e_ped50el.log"; then
  fail "stability warnings:"; grep -i "stability\|too stiff" "$tmp/err" | sed 's/^/  | /'
fi
python3 "$src/models/e_ped50el/summary.py" "$tmp/run" >"$tmp/summary" 2>"$tmp/err" || { fail "summary.py failed"; cat "$tmp/err"; }
cat "$tmp/summary"
grep -q "(textbook order)" "$tmp/summary" || fail "the sequence is not bumper, pelvis on the bonnet edge, thorax, head"
grep -Eq "^head impact: [0-9.]+ ms on the (hood|windscreen)" "$tmp/summary" || fail "no head impact on the car"
grep -q "wrap-around distance" "$tmp/summary" || fail "no wrap-around distance"
grep -q "^released joints:" "$tmp/summary" || fail "no fracture report"
# Issue 14: the values, not only their presence.
source "$(dirname "$0")/e_ped50el_pins.sh"
pin_e_ped50el direct "$tmp/run" "$tmp/summary"
# Issue 5: the criteria of Table 5.11 from the PEAK file, and filtered time histories.
for c in HIC_inj Con3msHeadCG_inj Con3msTorsoUp_inj Cum3msHeadCG_inj Cum3msTorsoUp_inj VCSternum_inj; do
  grep -Eq "^  $c +[0-9.e+-]+" "$tmp/summary" || fail "no $c in the summary"
done
grep -q "^filter,CFC1000" "$tmp/run/e_ped50el.lac.csv" || fail "e_ped50el.lac.csv is not filtered CFC1000"
grep -q "^signal,.*NeckUpFX_SHEAR" "$tmp/run/e_ped50el.injury.csv" || fail "no NeckUpFX_SHEAR in the INJURY file"
# The summary of a run directory without the files says which file is missing, exit 1.
mkdir -p "$tmp/empty"
python3 "$src/models/e_ped50el/summary.py" "$tmp/empty" >/dev/null 2>"$tmp/err"
rc=$?
[ "$rc" -eq 1 ] || fail "summary.py on an empty run directory: exit $rc, expected 1"
grep -q "e_ped50el.cntfrc.csv: missing" "$tmp/err" || { fail "summary.py does not name the missing file"; cat "$tmp/err"; }
# A time history without the head column names the file and the column.
cp "$tmp/run/e_ped50el.cntfrc.csv" "$tmp/run/e_ped50el.lvl.csv" "$tmp/run/e_ped50el.log" "$tmp/empty/"
sed 's/HeadCG_lps/Other_lps/g' "$tmp/run/e_ped50el.lps.csv" >"$tmp/empty/e_ped50el.lps.csv"
python3 "$src/models/e_ped50el/summary.py" "$tmp/empty" >/dev/null 2>"$tmp/err"
grep -q "e_ped50el.lps.csv: no column HeadCG_lps X" "$tmp/err" || { fail "summary.py does not name the missing column"; cat "$tmp/err"; }
if [ "$fails" -ne 0 ]; then echo "$fails failure(s)"; exit 1; fi
echo "e_ped50el run test: ok"
