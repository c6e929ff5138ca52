#!/usr/bin/env bash
# Tool test: runs the manikin-check executable and asserts exit codes, stdout and stderr.
# usage: manikin_check_test.sh path/to/manikin-check source_dir
set -u
check=$1
src=$2
. "$(dirname "$0")/tool_test_lib.sh"

expect 0 "help" -- "$check" --help
contains "$tmp/out" "usage: manikin-check deck.xml" "help text"

expect 2 "no deck" -- "$check"
contains "$tmp/err" "manikin-check: no deck given" "no deck message"
expect 2 "unknown option" -- "$check" --frobnicate x.xml
contains "$tmp/err" "unknown option '--frobnicate'" "unknown option message"
expect 2 "bad format" -- "$check" --format yaml x.xml
expect 2 "two decks" -- "$check" a.xml b.xml

expect 0 "clean model" -- "$check" "$src/models/e_double_pendulum.xml"
contains "$tmp/err" "0 errors, 0 warnings - ok" "clean summary"

expect 1 "missing file" -- "$check" "$tmp/nope.xml"
contains "$tmp/err" "$tmp/nope.xml: error: cannot open deck file" "missing file message"

cat >"$tmp/bad.xml" <<'XML'
<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="1" TIME_STEP="1e-5"/>
<CONTROL_OUTPUT TIME_STEP="1e-5"/>
<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="B" MASS="-1" INERTIA="1 1 1 0 0 0"/>
</SYSTEM.MODEL>
</MADYMO>
XML
expect 1 "errors" -- "$check" "$tmp/bad.xml"
contains "$tmp/err" "$tmp/bad.xml:5: error: MASS must be > 0, got -1" "error text"
contains "$tmp/err" "$tmp/bad.xml:3: warning: output TIME_STEP" "warning text"

expect 1 "json" -- "$check" --format json "$tmp/bad.xml"
contains "$tmp/out" "\"line\": 5, \"severity\": \"error\", \"message\": \"MASS must be > 0, got -1\"" "json"

# Warnings alone pass, unless --strict.
sed -e 's/MASS="-1"/MASS="1"/' -e 's#</SYSTEM.MODEL>#<JOINT.FREE NAME="J"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="B"/></JOINT.FREE></SYSTEM.MODEL>#' \
  "$tmp/bad.xml" >"$tmp/warn.xml"
expect 0 "warnings only" -- "$check" "$tmp/warn.xml"
expect 1 "strict" -- "$check" --strict "$tmp/warn.xml"

# Rounded published inertias that break the triangle inequality by a few percent
# (rounded_inertia.xml, shared with manikin_sim_test.sh): a warning
# with the amount at the INERTIA's line; an error under --strict.
cp "$(dirname "$0")/rounded_inertia.xml" "$tmp/rounded.xml"
expect 0 "rounded inertia" -- "$check" "$tmp/rounded.xml"
contains "$tmp/err" "$tmp/rounded.xml:4: warning: inertia of BODY.RIGID 'Foot_bod' breaks the triangle inequality: Ixx + Iyy < Izz by 2.3 % (0.0112 + 0.0105 < 0.0222 kg*m^2)" "rounded inertia warning"
expect 1 "rounded inertia, strict" -- "$check" --strict "$tmp/rounded.xml"
contains "$tmp/err" "0 errors, 1 warning" "rounded inertia, strict summary"

# Include directories.
mkdir -p "$tmp/lib" "$tmp/deck"
printf '<MADYMO_INCLUDE/>\n' >"$tmp/lib/m_inc.xml"
printf '<MADYMO>\n<CONTROL_ANALYSIS.TIME TIME_END="1" TIME_STEP="1e-5"/>\n<INCLUDE FILE="m_inc.xml"/>\n</MADYMO>\n' >"$tmp/deck/d.xml"
expect 1 "include not found" -- "$check" "$tmp/deck/d.xml"
expect 0 "include with -I" -- "$check" -I "$tmp/lib" "$tmp/deck/d.xml"

# Garbage never crashes: random bytes give exit 1 and a diagnostic.
head -c 4096 /dev/urandom >"$tmp/garbage.xml"
expect 1 "garbage" -- "$check" "$tmp/garbage.xml"
contains "$tmp/err" "garbage.xml" "garbage diagnostic"

# --summary: the compiled model's bodies, systems, joints and contacts (the double pendulum:
# two 1 kg rods of 0.5 m, m*L^2/12 = 0.02083 about their centres).
expect 0 "summary" -- "$check" "$src/models/e_double_pendulum.xml" --summary
contains "$tmp/out" "  Pendulum      2      2     2      2.000   0.0000   0.3536  -0.3536" "summary: system mass and centre"
contains "$tmp/out" "joints: 2 with 2 degrees of freedom, 0 locked at the start: JOINT.REVO 2" "summary: joints"
contains "$tmp/out" "contacts: 1 with 2 candidate surface pairs" "summary: contacts"
expect 2 "summary with json" -- "$check" "$src/models/e_double_pendulum.xml" --summary --format json
# A deck the language checks pass and the compile step refuses (generalised coordinates):
# manikin-check refuses it with the compiler's error, as manikin-sim does; no summary.
cat >"$tmp/q1.xml" <<'DECK'
<MADYMO RELEASE="R7.6">
<CONTROL_ANALYSIS.TIME TIME_END="0.1" TIME_STEP="1e-5"/>
<SYSTEM.MODEL ID="1" NAME="S">
<BODY.RIGID NAME="A" MASS="1" INERTIA="1 1 1 0 0 0"/>
<JOINT.SPHE NAME="J"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="A"/></JOINT.SPHE>
<INITIAL.JOINT_POS JOINT="J" Q1="1.4142135624"/>
</SYSTEM.MODEL>
</MADYMO>
DECK
expect 1 "a deck that does not compile" -- "$check" "$tmp/q1.xml"
contains "$tmp/err" "q1.xml:6: error: INITIAL.JOINT_POS of JOINT.SPHE 'J': Q1: generalised coordinates are not read" "compile error named"
contains "$tmp/err" "q1.xml: 1 error, 0 warnings" "compile error counted"
expect 1 "summary of a deck that does not compile" -- "$check" "$tmp/q1.xml" --summary
[ -s "$tmp/out" ] && { echo "FAIL: a summary was printed for a deck that does not compile"; fails=$((fails + 1)); }
expect 1 "summary of a bad deck" -- "$check" "$tmp/garbage.xml" --summary
[ -s "$tmp/out" ] && { echo "FAIL: a summary was printed for a deck with errors"; fails=$((fails + 1)); }

# The mends docs/vendor-decks.md gives work: its sed line removes the neutral generalised
# coordinates a vendor exporter writes, and the SURFACE_LIST_EXCL an error suggests, put in
# the group it names, leaves the surfaces without CHAR out. Both decks then pass.
rejects="$src/tests/data/compile-rejects"
expect 1 "vendor generalised coordinates" -- "$check" "$rejects/14_vendor_generalised_coordinates.xml"
sed -E 's/ Q[1-7]="(0(\.0*)?|1\.4142135624)"//g' "$rejects/14_vendor_generalised_coordinates.xml" >"$tmp/q_mended.xml"
expect 0 "neutral generalised coordinates removed by the documented sed line" -- "$check" "$tmp/q_mended.xml"
expect 1 "group surfaces without CHAR" -- "$check" "$rejects/15_group_surfaces_without_char.xml"
excl=$(grep -o 'SURFACE_LIST_EXCL="[^"]*" in GROUP_MB '"'"'[^'"'"']*'"'" "$tmp/err")
group=${excl##*GROUP_MB \'}
group=${group%\'}
[ "$group" = "Arm_gmb" ] || { echo "FAIL: the error names no group to mend ($excl)"; fails=$((fails + 1)); }
sed "s#<GROUP_MB NAME=\"$group\"#<GROUP_MB NAME=\"$group\" ${excl%% in GROUP_MB*}#" \
  "$rejects/15_group_surfaces_without_char.xml" >"$tmp/excl_mended.xml"
expect 0 "the suggested SURFACE_LIST_EXCL mends the contact" -- "$check" "$tmp/excl_mended.xml"

if [ "$fails" -ne 0 ]; then echo "$fails check(s) failed"; exit 1; fi
echo "all manikin-check tool tests passed"
