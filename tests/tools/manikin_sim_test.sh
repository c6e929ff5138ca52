#!/usr/bin/env bash
# Tool test: runs manikin-sim and asserts exit codes, messages and the files of a run.
# usage: manikin_sim_test.sh path/to/manikin-sim source_dir
set -u
sim=$1
src=$2
. "$(dirname "$0")/tool_test_lib.sh"

expect 0 "help" -- "$sim" --help
contains "$tmp/out" "usage: manikin-sim deck.xml" "help text"
expect 2 "no deck" -- "$sim"
contains "$tmp/err" "manikin-sim: no deck given" "no deck message"
expect 2 "unknown option" -- "$sim" --frobnicate x.xml
expect 2 "bad end time" -- "$sim" --end soon x.xml
contains "$tmp/err" "--end 'soon' is not a number (a time in seconds)" "bad end message"
expect 2 "two decks" -- "$sim" a.xml b.xml

# A missing deck and a broken deck are rejected with file and line; nothing is run.
expect 1 "missing deck" -- "$sim" "$tmp/none.xml" -o "$tmp/none"
contains "$tmp/err" "none.xml" "missing deck names the file"
cat >"$tmp/broken.xml" <<'XML'
<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="0.1" TIME_STEP="1e-4"/>
<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="A" MASS="-1" INERTIA="1 1 1 0 0 0"/>
</SYSTEM.MODEL>
</MADYMO>
XML
expect 1 "broken deck" -- "$sim" "$tmp/broken.xml" -o "$tmp/broken"
contains "$tmp/err" "broken.xml:4: error:" "broken deck names the line"
contains "$tmp/err" "not run" "broken deck is not run"
if [ -e "$tmp/broken" ]; then echo "FAIL: a rejected deck left a run directory"; fails=$((fails + 1)); fi

# Rounded published inertias that break the triangle inequality by a few percent
# (rounded_inertia.xml, shared with manikin_check_test.sh): the deck
# runs, with the checker's warning (and its amount) at the INERTIA's line.
cp "$(dirname "$0")/rounded_inertia.xml" "$tmp/rounded.xml"
expect 0 "rounded inertia runs" -- "$sim" "$tmp/rounded.xml" -o "$tmp/rounded" --quiet
contains "$tmp/err" "rounded.xml:4: warning: inertia of BODY.RIGID 'Foot_bod' breaks the triangle inequality: Ixx + Iyy < Izz by 2.3 %" "rounded inertia warning"
contains "$tmp/rounded/rounded.log" "completed at t = 0.01 s" "rounded inertia run completes"

# The example deck runs; its files are there, the log has the energy balance.
expect 0 "example run" -- "$sim" "$src/models/e_double_pendulum.xml" -o "$tmp/dp" --end 0.05 --quiet
for f in e_double_pendulum.log e_double_pendulum.lac.csv e_double_pendulum.frc.csv e_double_pendulum.jntpos \
         e_double_pendulum.kin.h5; do
  exists "$tmp/dp/$f" "example output"
done
contains "$tmp/dp/e_double_pendulum.log" "completed at t = 0.05 s" "log: completion"
contains "$tmp/dp/e_double_pendulum.log" "energy balance error" "log: energy"
if [ -s "$tmp/out" ]; then echo "FAIL: --quiet printed to stdout"; fails=$((fails + 1)); fi

# Without --quiet, on a pipe (no terminal), progress comes as a line per 10 %: the callback
# outlives the block that set it up (ASan caught it writing to a dead stack slot once).
# (progress is reported at most every 0.2 s of wall time: the run is long enough for some)
expect 0 "example run with progress" -- "$sim" "$src/models/e_double_pendulum.xml" -o "$tmp/dp2" --end 5
contains "$tmp/err" "progress: t = " "progress lines"
contains "$tmp/out" "completed at t = 5 s" "stdout log: completion"

# An unstable deck stops with exit 1, says why, and leaves its output readable.
cat >"$tmp/stiff.xml" <<'XML'
<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="1" TIME_STEP="1e-3"/>
<CONTROL_OUTPUT TIME_STEP="1e-3"><TIME_HISTORY_MB JOINT_DOF_OUTPUT_LIST="ALL"/></CONTROL_OUTPUT>
<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="M" MASS="1" INERTIA="0.01 0.01 0.01 0 0 0"/>
<JOINT.TRAN NAME="Slide"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="M"/></JOINT.TRAN>
<INITIAL.JOINT_POS JOINT="Slide" D1="0.01"/>
<CHARACTERISTIC.LOAD NAME="Stiff" LOAD_FUNC="k"/>
<RESTRAINT.JOINT NAME="Stiff_res" JOINT="Slide" Q1_CHAR="Stiff"/>
<OUTPUT_JOINT_DOF NAME="Dofs" JOINT_LIST="ALL"/>
<FUNCTION.XY NAME="k"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
-1 -1e8
1 1e8
]]></TABLE></FUNCTION.XY>
</SYSTEM.MODEL>
</MADYMO>
XML
expect 1 "unstable run" -- "$sim" "$tmp/stiff.xml" -o "$tmp/stiff" --quiet
contains "$tmp/err" "run stopped:" "unstable run message"
contains "$tmp/err" "at t = " "unstable run names the time"
exists "$tmp/stiff/stiff.jps.csv" "unstable run output"
exists "$tmp/stiff/stiff.log" "unstable run log"
contains "$tmp/err" "the element with the largest power is the restraint 'Stiff_res' (" "unstable run names the element"

# The same deck under INT_MTH="RUNGE_KUTTA" (issue 14) stops with the same report as under
# EULER (the time, the element with the largest power and its file:line), every output
# written up to then, exit status 1, no internal error: first caught by the energy check at
# an output time, then, with outputs 0.5 s apart, by a non-finite RK4 stage between them.
sed 's/TIME_STEP="1e-3"\/>/TIME_STEP="1e-3" INT_MTH="RUNGE_KUTTA"\/>/' "$tmp/stiff.xml" >"$tmp/stiff_rk.xml"
sed 's/<CONTROL_OUTPUT TIME_STEP="1e-3">/<CONTROL_OUTPUT TIME_STEP="0.5">/' "$tmp/stiff_rk.xml" >"$tmp/stiff_rk_stage.xml"
contains "$tmp/stiff_rk.xml" 'INT_MTH="RUNGE_KUTTA"' "RK4 deck made"
contains "$tmp/stiff_rk_stage.xml" '<CONTROL_OUTPUT TIME_STEP="0.5">' "RK4 stage deck made"
expect 1 "unstable RK4 run" -- "$sim" "$tmp/stiff_rk.xml" -o "$tmp/stiff_rk" --quiet
contains "$tmp/err" "run stopped: energy blow-up at t = " "RK4 blow-up names the time"
contains "$tmp/err" "the element with the largest power is the restraint 'Stiff_res' (${tmp}/stiff_rk.xml:9)" \
  "RK4 blow-up names the element and its line"
expect 1 "RK4 stage blow-up" -- "$sim" "$tmp/stiff_rk_stage.xml" -o "$tmp/stiff_rk_stage" --quiet
contains "$tmp/err" "run stopped: the solution became non-finite at t = " "RK4 stage blow-up names the time"
contains "$tmp/err" "(RUNGE_KUTTA stage " "RK4 stage blow-up names the stage"
contains "$tmp/err" "the element with the largest power is the restraint 'Stiff_res' (${tmp}/stiff_rk_stage.xml:9)" \
  "RK4 stage blow-up names the element and its line"
if grep -q "internal error" "$tmp/err"; then echo "FAIL: RK4 blow-up is an internal error"; fails=$((fails + 1)); fi
contains "$tmp/stiff_rk_stage/stiff_rk_stage.log" "stopped: the solution became non-finite" "RK4 log ends with the report"
contains "$tmp/stiff_rk_stage/stiff_rk_stage.log" "energy balance error:" "RK4 log is complete"
# The time history holds every output time before the blow-up (t = 0), the last frame of the
# kinematics is there.
rows=$(grep -c '^[0-9]' "$tmp/stiff_rk_stage/stiff_rk_stage.jps.csv" || true)
if [ "${rows:-0}" -ne 1 ]; then
  echo "FAIL: the RK4 time history has ${rows:-0} rows, not 1"; fails=$((fails + 1))
fi
exists "$tmp/stiff_rk_stage/stiff_rk_stage.kin.h5" "RK4 kinematics file"

# ---- Initial contacts and the energy check (issue 22): a ball whose floor has its normal
# reversed completes, but stderr and the log warn at the start (with the hint) and once when
# the energy balance goes wrong; the run directory holds the initial-contact CSV. The
# example pendulum gets no warning.
cat >"$tmp/reversed.xml" <<'XML'
<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="0.2" TIME_STEP="1e-4"/>
<SYSTEM.REF_SPACE NAME="Ground">
<SURFACE.PLANE NAME="Floor_pln" POINT_1="-1 -1 0" POINT_2="-1 1 0" POINT_3="1 -1 0"/>
</SYSTEM.REF_SPACE>
<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="Ball" MASS="2" INERTIA="0.01 0.01 0.01 0 0 0"/>
<JOINT.FREE NAME="Ball_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Ball"/></JOINT.FREE>
<INITIAL.JOINT_POS JOINT="Ball_jnt" D3="0.1"/>
<SURFACE.ELLIPSOID NAME="Ball_ell" SEMI_AXIS="0.1 0.1 0.1" CHAR="Soft"><CRDSYS_OBJECT_1.MB BODY="Ball"/></SURFACE.ELLIPSOID>
<CHARACTERISTIC.CONTACT NAME="Soft" LOAD_FUNC="k"/>
<FUNCTION.XY NAME="k"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 0
1 1e5
]]></TABLE></FUNCTION.XY>
</SYSTEM.MODEL>
<CONTACT.MB_MB NAME="Ball_Floor" MASTER_SURFACE="/S/Ball_ell" SLAVE_SURFACE="/Ground/Floor_pln">
  <CONTACT_FORCE.CHAR CONTACT_TYPE="MASTER"/>
</CONTACT.MB_MB>
<FUNCTION.XY NAME="g"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 -9.81
1 -9.81
]]></TABLE></FUNCTION.XY>
<LOAD.SYSTEM_ACC NAME="Gravity" SYSTEM_LIST="ALL" AZ_FUNC="g"/>
</MADYMO>
XML
expect 0 "reversed plane" -- "$sim" "$tmp/reversed.xml" -o "$tmp/reversed" --quiet
contains "$tmp/err" "reversed.xml:18: warning: contact 'Ball_Floor': master 'Ball_ell'" "initial warning names the contact"
contains "$tmp/err" "start 200 mm deep in each other, 200 % of the thinner surface" "initial warning gives the depth"
contains "$tmp/err" "is the plane's normal reversed? swap POINT_2 and POINT_3" "initial warning hint"
contains "$tmp/err" "the energy balance is off by more than 1 % of the work done" "energy warning"
if [ "$(grep -c 'energy balance is off' "$tmp/err")" -ne 1 ]; then
  echo "FAIL: the energy warning is not printed exactly once"; fails=$((fails + 1))
fi
contains "$tmp/reversed/reversed.log" "is the plane's normal reversed?" "log: initial warning"
contains "$tmp/reversed/reversed.log" "the element with the largest power is the contact 'Ball_Floor'" "log: energy warning"
contains "$tmp/reversed/reversed.contact_init.csv" "# manikin contact-init 1" "contact-init version line"
contains "$tmp/reversed/reversed.contact_init.csv" \
  "/Ball_Floor,/S/Ball_ell,/S/Ball,/Ground/Floor_pln,REF_SPACE,behind,-0.2,/S/Ball_ell,0.1,2" "contact-init row"
expect 0 "pendulum without warnings" -- "$sim" "$src/models/e_double_pendulum.xml" -o "$tmp/dp3" --end 0.05 --quiet
if grep -q "warning" "$tmp/err"; then echo "FAIL: the pendulum run warned"; sed 's/^/  | /' "$tmp/err"; fails=$((fails + 1)); fi
exists "$tmp/dp3/e_double_pendulum.contact_init.csv" "pendulum contact-init file"

if [ "$fails" -ne 0 ]; then echo "$fails failure(s)"; exit 1; fi
echo "manikin-sim tool test: ok"
