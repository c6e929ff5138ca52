#!/usr/bin/env bash
# The settling workflow (tools/settle.sh, seed 5.3.2): the pedestrian comes to rest on the
# ground; manikin-jntpos writes the last frame into the impact deck; the impact starts from
# exactly the settled posture (every joint of both JNTPOS frames agrees to round-off), and its
# results are pinned within the bands of e_ped50el_pins.sh (HIC, head impact, wrap-around
# distance, fracture times, energy balance): the figures of docs/models/h_ped50el.md.
#   settling_test.sh MANIKIN_SIM MANIKIN_JNTPOS SOURCE_DIR
sim=$1 jntpos=$2 src=$3
source "$src/tests/tools/tool_test_lib.sh"
cd "$src" || exit 1
expect 0 "settling run" -- "$sim" models/e_ped50el_settle.xml -o "$tmp/settle" --quiet
log="$tmp/settle/e_ped50el_settle.log"
contains "$log" "completed at t = 1 s" "settling ran to the end"
# At rest: the kinetic energy at the end below 1 mJ, and the model sank into the ground a
# few millimetres from where the deck placed it.
awk '/^energy \[J\]: kinetic/ { split($0, a, "-> "); split(a[2], b, ","); if (!(b[1] + 0 < 1e-3)) { print "FAIL: kinetic energy at the end " b[1] " J"; exit 1 } }' "$log" || fails=$((fails + 1))
last() { awk -v f="$1" '/^frame/ { n = 0; delete rows } !/^(#|frame)/ { rows[++n] = $0 } END { for (i = 1; i <= n; ++i) print rows[i] }' "$1"; }
last "$tmp/settle/e_ped50el_settle.jntpos" >"$tmp/settled.txt"
d3=$(awk '$1 == "/Ped/Human_jnt" { for (i = 3; i <= NF; ++i) if ($i ~ /^D3=/) print substr($i, 4) }' "$tmp/settled.txt")
awk -v d="$d3" 'BEGIN { s = 0.923568214 - d; if (!(s > 0.001 && s < 0.01)) { print "FAIL: Human_jnt sank " s " m"; exit 1 } }' || fails=$((fails + 1))

expect 0 "import" -- "$jntpos" "$tmp/settle/e_ped50el_settle.jntpos" models/e_ped50el.xml -o "$tmp/e_ped50el.xml" -I models
contains "$tmp/out" "18 INITIAL.JOINT_POS written" "all positioning joints imported"
expect 0 "the impact from the settled posture" -- "$sim" "$tmp/e_ped50el.xml" -o "$tmp/impact" -I models --quiet
# The impact's first frame against the settled frame, value by value.
awk '/^frame/ { if (seen++) exit } !/^(#|frame)/ { print }' "$tmp/impact/e_ped50el.jntpos" >"$tmp/start.txt"
awk 'NR == FNR { s[$1] = $0; next }
     $1 !~ /^\/Ped\// { next }
     { if (!($1 in s)) { print "FAIL: " $1 " not in the settled frame"; bad = 1; next }
       n = split($0, a, " "); split(s[$1], b, " ")
       for (i = 3; i <= n; ++i) { split(a[i], x, "="); split(b[i], y, "="); d = x[2] - y[2]; if (d < 0) d = -d
         if (x[1] != y[1] || d > 1e-12) { print "FAIL: " $1 " " a[i] " starts away from the settled " b[i]; bad = 1 } }
       m++ }
     END { if (m < 40) { print "FAIL: only " m " joints compared"; bad = 1 } exit bad }' "$tmp/settled.txt" "$tmp/start.txt" ||
  fails=$((fails + 1))
# The impact's results (the summary reads the deck the log names, $tmp/e_ped50el.xml).
expect 0 "summary.py of the settled impact" -- python3 models/e_ped50el/summary.py "$tmp/impact" --out "$tmp/summary.txt"
source "$src/tests/models/e_ped50el_pins.sh"
pin_e_ped50el settled "$tmp/impact" "$tmp/summary.txt"
[ "$fails" -eq 0 ] && echo "settling workflow: ok"
exit $((fails > 0))
