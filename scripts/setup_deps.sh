#!/usr/bin/env bash
# Installs every dependency from Debian's archive (no PyPI, nothing downloaded at configure time).
# Idempotent: it does nothing when all packages are already there.
#
#   setup_deps.sh          the host: everything, with the C++ test and benchmark libraries
#                          and clang's sanitizers and libFuzzer
#   setup_deps.sh --root   the other Debian release's root (setup_root.sh): what builds and
#                          tests the module and the add-on there (its Blender, compiler,
#                          OpenMesh, pybind11, Python), without GoogleTest and CGAL
set -euo pipefail
source "$(dirname "$0")/matrix_common.sh"
PACKAGES=(
  build-essential cmake ninja-build
  libopenmesh-dev libeigen3-dev pybind11-dev
  python3-dev python3-numpy python3-pytest python3-venv
  # Dask distributed, for esr-batch --scheduler (bookworm 2022.12, trixie 2024.12)
  python3-distributed
  blender
  # X libraries PyPI's bpy links to that Debian's blender does not pull in (scripts/setup_bpy.sh)
  libx11-6 libxi6 libxrender1 libxfixes3 libxkbcommon0 libsm6 libice6
  # Blender's window in the window test (tests/blender/test_window.py): a virtual X server,
  # input (xdotool), the screen's pixels (xwd, in x11-apps); xauth for xvfb-run
  # (blend_samples/make_samples.py); Mesa's GLX and its software renderer (llvmpipe), which
  # draw the window without a GPU (libGL reaches them only through an alternative dependency)
  xvfb xauth xdotool x11-apps libglx-mesa0 libgl1-mesa-dri
)
case "$HOST_CODENAME" in  # the 64-bit time_t transition renamed some libraries in trixie
  bookworm) PACKAGES+=(libxt6) ;;
  trixie) PACKAGES+=(libxt6t64) ;;
esac
case "${1:-}" in
  "") PACKAGES+=(googletest libgtest-dev libcgal-dev clang libclang-rt-dev) ;;  # clang: scripts/sanitize.sh
  --root) ;;
  *) matrix_fail "usage: setup_deps.sh [--root]" ;;
esac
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
