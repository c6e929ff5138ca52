#!/usr/bin/env bash
# Installs the Debian packages Manikin needs to build and test, and only those that are
# missing. Idempotent: a second run installs nothing. Uses sudo when not run as root.
#   install-deps.sh           what the build, the tests and the demo need
#   install-deps.sh --peers   also the peer of make bench-peers (MuJoCo 2.2.2) and GNU time
#   install-deps.sh --count   also valgrind, for make bench-count (instruction counts)
set -euo pipefail

packages=(
  build-essential cmake ccache pkg-config clang-format clang-tidy
  libeigen3-dev libtinyxml2-dev libhdf5-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libpng-dev libosmesa6-dev libassimp-dev libcgal-dev
  python3
)
if [ "${1:-}" = "--peers" ]; then
  packages+=(libmujoco-dev libmujoco-samples time)
fi
if [ "${1:-}" = "--count" ]; then
  packages+=(valgrind)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then sudo="sudo"; else
    echo "install-deps: not root and no sudo; install these by hand: ${missing[*]}" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
# Refresh the package lists only when an install from the current lists fails.
if ! $sudo apt-get install -y --no-install-recommends "${missing[@]}"; then
  $sudo apt-get update
  $sudo apt-get install -y --no-install-recommends "${missing[@]}"
fi
