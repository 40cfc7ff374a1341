#!/usr/bin/env bash
# Installs every dependency from Debian's archive (no PyPI, nothing downloaded at configure time).
# Idempotent: it does nothing when all packages are already there.
set -euo pipefail
PACKAGES=(
  build-essential cmake ninja-build
  clang libclang-rt-dev
  libopenmesh-dev libeigen3-dev pybind11-dev
  python3-dev python3-numpy python3-pytest
  googletest libgtest-dev
  libcgal-dev
  blender
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup_deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
echo "setup_deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
