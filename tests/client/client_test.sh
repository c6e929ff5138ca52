#!/usr/bin/env bash
# The installed libraries used by a client built without -march=native: installs the build
# tree into a scratch prefix, configures and builds tests/client/ against it with the
# client's own flags, then compiles two decks and steps them. Fails when the client does not
# build, when its compile line carries -march (the package must not impose it), or when the
# run does not end cleanly with the expected time (a layout mismatch between the libraries
# and the client ends in "double free or corruption" or garbage).
# Usage: client_test.sh <build dir> <source dir> <scratch dir> <c++ compiler>
set -euo pipefail
build=$1
src=$2
work=$3
cxx=$4
rm -rf "$work"
mkdir -p "$work"

# Install into the scratch prefix (the libraries, headers, package files and tools).
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"

# Configure and build the client with its own flags: no CMAKE_CXX_FLAGS, no -march.
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$src/tests/client" -B "$work/client" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_CXX_FLAGS= "${launcher[@]}" \
  -DCMAKE_PREFIX_PATH="$work/prefix" >"$work/configure.log"
cmake --build "$work/client" >"$work/build.log"
if grep -q -- '-march' "$work/client/compile_commands.json"; then
  echo "FAIL: the client's compile line carries -march:"
  grep -- '-march' "$work/client/compile_commands.json"
  exit 1
fi
if grep -q -- '-march=native' "$build/compile_commands.json"; then
  echo "the libraries are built with -march=native, the client without"
else
  echo "note: the libraries are built without -march=native (MANIKIN_NATIVE=OFF or unsupported)"
fi

# Compile and step: the double pendulum (400 steps of 1e-5 s) and the pedestrian impact
# (200 steps of 1e-5 s), each ending at the expected time.
check_run() {
  local deck=$1 steps=$2 time=$3
  local out
  if ! out=$("$work/client/manikin_client" "$src/models/$deck" "$steps" 2>&1); then
    echo "FAIL: manikin_client $deck $steps:"
    echo "$out"
    exit 1
  fi
  echo "$deck: $out"
  if [[ "$out" != "time $time s,"* ]]; then
    echo "FAIL: $deck: expected time $time s after $steps steps"
    exit 1
  fi
}
check_run e_double_pendulum.xml 400 0.004000
check_run e_ped50el.xml 200 0.002000
echo "PASS"
