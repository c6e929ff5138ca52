#!/usr/bin/env bash
# What manikin-check accepts, manikin-sim runs: every deck of the compile-rejection corpus,
# of the bad-deck corpus and of models/ goes to both tools, which must give the same verdict
# (exit status) and the same diagnostics, line for line (`file:line: kind: text`).
# manikin-sim is asked with --dry-run (its compile step, no run); the decks it refuses are
# also given to it for a real run, which must stop before running with the same report.
# usage: check_sim_agree_test.sh path/to/manikin-check path/to/manikin-sim source_dir
set -u
check=$1
sim=$2
src=$3
. "$(dirname "$0")/tool_test_lib.sh"

# The diagnostics of a tool's stderr: the lines `file:line: error|warning: ...`.
diagnostics() { grep -E '^[^ ]+:([0-9]+:)? (error|warning): ' "$1" || true; }

decks=0
refused=0
cd "$src" || exit 1
for deck in tests/data/compile-rejects/*.xml tests/data/bad-decks/*.xml tests/data/facets/*.xml models/*.xml \
  models/validation/*.xml; do
  decks=$((decks + 1))
  "$check" "$deck" -I models >"$tmp/check.out" 2>"$tmp/check.err"
  c=$?
  "$sim" "$deck" -I models --dry-run >"$tmp/sim.out" 2>"$tmp/sim.err"
  s=$?
  if [ "$c" -ne "$s" ]; then
    echo "FAIL: $deck: manikin-check exits $c, manikin-sim --dry-run $s"
    sed 's/^/  check: /' "$tmp/check.err"; sed 's/^/  sim: /' "$tmp/sim.err"
    fails=$((fails + 1))
    continue
  fi
  diagnostics "$tmp/check.err" >"$tmp/check.diag"
  diagnostics "$tmp/sim.err" >"$tmp/sim.diag"
  if ! cmp -s "$tmp/check.diag" "$tmp/sim.diag"; then
    echo "FAIL: $deck: the two tools' diagnostics differ"
    diff "$tmp/check.diag" "$tmp/sim.diag" | sed 's/^/  /'
    fails=$((fails + 1))
  fi
  # A refused deck: a real run stops before it starts, with the same diagnostics and no
  # run directory.
  if [ "$c" -ne 0 ]; then
    refused=$((refused + 1))
    rm -rf "$tmp/run"
    "$sim" "$deck" -I models -o "$tmp/run" --quiet >"$tmp/run.out" 2>"$tmp/run.err"
    r=$?
    diagnostics "$tmp/run.err" >"$tmp/run.diag"
    if [ "$r" -ne 1 ] || ! cmp -s "$tmp/check.diag" "$tmp/run.diag"; then
      echo "FAIL: $deck: manikin-check refuses it (exit $c); manikin-sim exits $r"
      diff "$tmp/check.diag" "$tmp/run.diag" | sed 's/^/  /'
      fails=$((fails + 1))
    fi
    [ -e "$tmp/run" ] && { echo "FAIL: $deck: a refused deck left a run directory"; fails=$((fails + 1)); }
    grep -q ' - not run$' "$tmp/run.err" || { echo "FAIL: $deck: no '- not run'"; fails=$((fails + 1)); }
  fi
done
# The corpora are there (a glob that matched nothing would pass vacuously).
[ "$decks" -ge 60 ] || { echo "FAIL: only $decks decks"; fails=$((fails + 1)); }
[ "$refused" -ge 40 ] || { echo "FAIL: only $refused refused decks"; fails=$((fails + 1)); }

if [ "$fails" -ne 0 ]; then echo "$fails check(s) failed"; exit 1; fi
echo "manikin-check and manikin-sim agree on $decks decks ($refused refused)"
