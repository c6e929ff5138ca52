#!/usr/bin/env bash
# Tool test: manikin-injury on CSV files that did not come from Manikin (a published HIC
# example written as test data would be: ms, g, a units row; a semicolon file of neck
# loads), on a Manikin run's own time history (the same figure as the run's PEAK file),
# and on bad input.
# usage: manikin_injury_test.sh path/to/manikin-injury path/to/manikin-sim source_dir
set -u
injury=$1
sim=$2
src=$3
. "$(dirname "$0")/tool_test_lib.sh"

# near FILE CRITERION VALUE REL: the criterion's value in a PEAK CSV within REL of VALUE
near() {
  local got
  got=$(awk -F, -v c="$2" '$1 == c { print $3 }' "$1")
  if [ -z "$got" ] || ! awk -v g="$got" -v w="$3" -v r="$4" 'BEGIN { d = g - w; if (d < 0) d = -d; exit !(d <= r * (w < 0 ? -w : w)) }'; then
    echo "FAIL: $2 = '$got', expected $3 within $4"; sed 's/^/  | /' "$1"; fails=$((fails + 1))
  fi
}

expect 0 "help" -- "$injury" --help
contains "$tmp/out" "usage: manikin-injury FILE --criterion LIST" "help text"
expect 2 "no file" -- "$injury"
contains "$tmp/err" "manikin-injury: no input file given" "no file message"
expect 2 "no criterion" -- "$injury" x.csv
contains "$tmp/err" "no --criterion given" "no criterion message"
expect 2 "bad filter" -- "$injury" x.csv -c HIC15 --filter CFC100
contains "$tmp/err" "': use CFC60, CFC180, CFC600, CFC1000 or NONE" "bad filter message"
expect 2 "bad unit" -- "$injury" x.csv -c HIC15 --acc-unit furlong
contains "$tmp/err" "--acc-unit 'furlong' is not a unit it knows" "bad unit message"

# A 100 g half-sine of 50 ms split into x and y components, in ms and g with a units row:
# Altair Activate's documented example (1 g: HIC 0.02048 over 10..40 ms with a 30 ms
# window) scaled by 100^2.5.
awk 'BEGIN { print "time,ax,ay,az"; print "ms,g,g,g";
  for (i = 0; i <= 500; i++) { t = i * 0.1; a = 100 * sin(3.141592653589793 * t / 50);
    printf "%.1f,%.12g,%.12g,0\n", t, 0.6 * a, 0.8 * a } }' >"$tmp/halfsine.csv"
expect 0 "half-sine" -- "$injury" "$tmp/halfsine.csv" -c HIC,CON3MS --window 0.03 --acc ax,ay,az --acc-unit g --time-unit ms --csv
cp "$tmp/out" "$tmp/hs.peak.csv"
near "$tmp/hs.peak.csv" HIC 2048 0.0005
contains "$tmp/hs.peak.csv" ",0.01,0.04," "HIC interval 10..40 ms"
near "$tmp/hs.peak.csv" CON3MS 99.556 0.0001
# The readable table and the files of -o.
expect 0 "half-sine -o" -- "$injury" "$tmp/halfsine.csv" -c HIC15 --acc ax,ay,az --acc-unit g --time-unit ms -o "$tmp/hs"
contains "$tmp/out" "HIC15" "table"
exists "$tmp/hs.peak" "PEAK text"
exists "$tmp/hs.peak.csv" "PEAK CSV"

# The units row is read: without any unit option the same file gives the same figures.
expect 0 "half-sine by its units row" -- "$injury" "$tmp/halfsine.csv" -c HIC,CON3MS --window 0.03 --acc ax,ay,az --csv
cp "$tmp/out" "$tmp/hs_row.peak.csv"
near "$tmp/hs_row.peak.csv" HIC 2048 0.0005
near "$tmp/hs_row.peak.csv" CON3MS 99.556 0.0001
# A unit option that contradicts the row is an error naming both; one that agrees is fine.
expect 1 "contradicting unit" -- "$injury" "$tmp/halfsine.csv" -c HIC15 --acc ax,ay,az --acc-unit m/s^2
contains "$tmp/err" "halfsine.csv:2: error: --acc-unit m/s^2 contradicts the units row, which gives column 'ax' in 'g'" "contradiction names both"
expect 1 "contradicting time unit" -- "$injury" "$tmp/halfsine.csv" -c HIC15 --acc ax,ay,az --time-unit s
contains "$tmp/err" "--time-unit s contradicts the units row, which gives the time column in 'ms'" "time contradiction"
# Units of a signal by PEAK: the time is in seconds whatever the file's unit.
expect 0 "PEAK in ms" -- "$injury" "$tmp/halfsine.csv" -c PEAK --signal ay --csv
contains "$tmp/out" "PEAK,PEAK,80,g,0.025,0.025" "PEAK value in the file's unit at t = 25 ms"
# An unknown unit in a column that is read names the column; other columns may say anything.
printf 'time,a,b\nms,furlong/fortnight,deg\n0,1,0\n1,1,0\n' >"$tmp/odd_unit.csv"
expect 1 "unknown unit in the row" -- "$injury" "$tmp/odd_unit.csv" -c HIC15 --acc a
contains "$tmp/err" "odd_unit.csv:2: error: column 'a': unit 'furlong/fortnight' of the units row is not an acceleration unit it knows" "unknown unit names the column"
# Other spellings of the same units.
printf 'Time;Fx;Fz;My\n[ms];kN;kN;Nmm\n' >"$tmp/spell.csv"
awk 'BEGIN { for (i = 0; i <= 400; i++) printf "%.4f;0;-1;40000\n", i * 0.1 }' >>"$tmp/spell.csv"
expect 0 "spellings" -- "$injury" "$tmp/spell.csv" -c NCF --force Fx,-,Fz --moment -,My,- --csv
cp "$tmp/out" "$tmp/spell.peak.csv"
near "$tmp/spell.peak.csv" NCF 0.2913699 0.0000005
# A decimal comma gets a hint.
printf 'time;a\n0;1,5\n0,001;1,5\n' >"$tmp/comma.csv"
expect 1 "decimal comma" -- "$injury" "$tmp/comma.csv" -c HIC15 --acc a
contains "$tmp/err" "comma.csv:2:3: error: column 'a': '1,5' is not a finite number (a decimal comma? numbers are read with a decimal point: 0.5, not 0,5)" "decimal comma hint"
# -o into a folder that does not exist yet: made; HIC's INJURY file holds the resultant in g.
expect 0 "-o into a new folder" -- "$injury" "$tmp/halfsine.csv" -c HIC15 --acc ax,ay,az -o "$tmp/new/dir/hs"
exists "$tmp/new/dir/hs.peak" "PEAK text in the new folder"
exists "$tmp/new/dir/hs.injury.csv" "INJURY file for HIC"
contains "$tmp/new/dir/hs.injury.csv" "HIC15" "INJURY file names the criterion"
contains "$tmp/new/dir/hs.injury.csv" "acceleration" "INJURY file holds the acceleration"
printf 'x' >"$tmp/afile"
expect 1 "-o under a file" -- "$injury" "$tmp/halfsine.csv" -c HIC15 --acc ax,ay,az -o "$tmp/afile/hs"
contains "$tmp/err" "cannot create the folder '$tmp/afile' of -o $tmp/afile/hs" "unusable folder named"

# Neck loads at rest in a semicolon file (another tool's export): Fz = -1000 N (compression),
# My = 40 N*m (flexion) give NCF = 1000/6160 + 40/310 with the Hybrid III 50th intercepts.
awk 'BEGIN { print "t;Fx;Fz;My"; for (i = 0; i <= 400; i++) printf "%.4f;0;-1;0.04\n", i * 0.0001 }' >"$tmp/neck.csv"
expect 0 "Nij" -- "$injury" "$tmp/neck.csv" -c NIJ,FFC --force Fx,-,Fz --moment -,My,- --force-unit kN --moment-unit kN*m --filter CFC600 --csv
cp "$tmp/out" "$tmp/neck.peak.csv"
near "$tmp/neck.peak.csv" NCF 0.2913699 0.0000005
near "$tmp/neck.peak.csv" NTE 0 0
near "$tmp/neck.peak.csv" FFC 1000 0.000001

# A Manikin run's own output: manikin-injury on its filtered time history gives the
# figure manikin-sim wrote to the PEAK file (the same implementation).
cat >"$tmp/sled.xml" <<'DECK'
<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="0.05" TIME_STEP="1e-5"/>
<CONTROL_OUTPUT TIME_STEP="1e-4"><TIME_HISTORY_MB BODY_OUTPUT_LIST="ALL" FILENAME="sled"/></CONTROL_OUTPUT>
<SYSTEM.MODEL NAME="Sled">
<BODY.RIGID NAME="Head" MASS="4.5" INERTIA="0.02 0.02 0.02 0 0 0"/>
<JOINT.FREE NAME="Head_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Head"/></JOINT.FREE>
<INITIAL.JOINT_VEL JOINT="Head_jnt" V4="0" V5="0" V6="0"/>
<OUTPUT_BODY NAME="HeadCG_lac" SIGNAL_TYPE="LIN_ACC" FILTER="CFC1000"><CRDSYS_OBJECT_1.MB BODY="Head"/></OUTPUT_BODY>
<INJURY.HIC NAME="HIC15_inj" OUTPUT_ACC="HeadCG_lac" TIME_WINDOW="0.015"/>
</SYSTEM.MODEL>
<FUNCTION.XY NAME="pulse"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 0
0.01 600
0.02 200
0.03 500
0.04 0
1 0
]]></TABLE></FUNCTION.XY>
<LOAD.SYSTEM_ACC NAME="Pulse" SYSTEM_LIST="ALL" AX_FUNC="pulse"/>
</MADYMO>
DECK
expect 0 "sled run" -- "$sim" "$tmp/sled.xml" -o "$tmp/sled" --quiet
exists "$tmp/sled/sled.peak.csv" "the run's PEAK file"
expect 0 "on the run's file" -- "$injury" "$tmp/sled/sled.lac.csv" -c HIC15 --acc HeadCG_lac:X,HeadCG_lac:Y,HeadCG_lac:Z --csv
want=$(awk -F, '$1 == "HIC15_inj" { print $3 }' "$tmp/sled/sled.peak.csv")
cp "$tmp/out" "$tmp/sled.tool.csv"
near "$tmp/sled.tool.csv" HIC15 "$want" 1e-12

# Bad input: the file, the line and the value.
printf 'time,a\n0,1\n0.001,x\n' >"$tmp/bad.csv"
expect 1 "bad cell" -- "$injury" "$tmp/bad.csv" -c HIC15 --acc a
contains "$tmp/err" "bad.csv:3:7: error: column 'a': 'x' is not a finite number" "bad cell message"
# The diagnostic is the whole line, in compiler form, with no tool prefix.
grep -q "^$tmp/bad.csv:3:7: error: " "$tmp/err" || { echo "FAIL: bad cell diagnostic not in compiler form"; fails=$((fails + 1)); }
printf 'time,a\n0,1\n0.002,1\n0.001,1\n' >"$tmp/unsorted.csv"
expect 1 "unsorted" -- "$injury" "$tmp/unsorted.csv" -c HIC15 --acc a
contains "$tmp/err" "unsorted.csv:4:1: error: time 0.001 does not follow 0.002; times must increase" "unsorted message"
printf 'time,a\n0,1\n0.001,1,2\n' >"$tmp/ragged.csv"
expect 1 "ragged" -- "$injury" "$tmp/ragged.csv" -c HIC15 --acc a
contains "$tmp/err" "ragged.csv:3: error: 3 cells, the header has 2 columns" "ragged message"
expect 1 "missing column" -- "$injury" "$tmp/halfsine.csv" -c HIC15 --acc ax,ay,aw
contains "$tmp/err" "no column 'aw' (columns: ax, ay, az)" "missing column message"
expect 1 "missing file" -- "$injury" "$tmp/none.csv" -c HIC15 --acc a
contains "$tmp/err" "none.csv: error: cannot open (No such file or directory)" "missing file message"
expect 1 "too short for 3 ms" -- "$injury" "$tmp/neck.csv" -c CON3MS --acc Fz --time-unit ms
contains "$tmp/err" "CON3MS: INJURY.CONTIGUOUS_3MS CON3MS:" "short signal message"
expect 1 "missing input" -- "$injury" "$tmp/halfsine.csv" -c VC --deflection ax
contains "$tmp/err" "VC needs --chest-depth" "VC without chest depth"
expect 2 "unknown criterion is a usage error" -- "$injury" "$tmp/halfsine.csv" -c HIC99 --acc ax
contains "$tmp/err" "unknown criterion 'HIC99'" "unknown criterion message"
[ -e "$tmp/x.peak" ] && { echo "FAIL: a PEAK file was written for a failed run"; fails=$((fails + 1)); }

if [ "$fails" -ne 0 ]; then echo "$fails failure(s)"; exit 1; fi
echo "manikin-injury tool test: ok"
