#!/usr/bin/env bash
# manikin-injury evaluates criteria on any CSV: it links manikin::injury and libcore, and no
# solver (manikin::sim) or scaling (manikin::scale) code (issue 14). Fails when a symbol of
# either namespace is in the executable.
set -euo pipefail
exe=$1
syms=$(nm -C "$exe" | grep -E 'manikin::(sim|scale)::' || true)
if [[ -n $syms ]]; then
  echo "$exe links solver or scaling code:" >&2
  echo "$syms" | head -20 >&2
  exit 1
fi
# The check itself must be able to fail: manikin-sim has solver symbols.
[[ $(nm -C "$2" | grep -cE 'manikin::sim::') -gt 0 ]] || { echo "nm found no manikin::sim symbol in $2" >&2; exit 1; }
echo "ok: $(basename "$exe") has no manikin::sim or manikin::scale symbol"
