#!/usr/bin/env bash
# The one test command: installs what is missing (scripts/setup_matrix.sh: this Debian's
# packages, the other Debian release's root, PyPI's bpy for each Python, all cached under
# $ESR_CACHE), builds, and runs every test suite:
#   - the C++ unit and regression tests under CTest;
#   - the module and CLI tests (tests/python) under each Python the module is built for: this
#     system's and, in the root, the other release's, each with its own build;
#   - the add-on tests (tests/blender) in four Blenders, each installing the same zip: both
#     Debian releases' Blender programs (3.4 and 4.3, `blender -b`) and PyPI's bpy modules
#     (4.5 LTS on CPython 3.11, 5.2 LTS on CPython 3.13); the programs also open their window
#     on a virtual X server and are clicked through the samples (test_window.py);
#   - the unit tests and a fixed-seed fuzz run of the readers and the remesher under ASan and
#     UBSan (scripts/sanitize.sh, clang, build-asan/).
# Every Blender suite runs even when one before it failed; the last lines name each Blender
# with its counts. Exits non-zero when any suite fails or is empty.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/matrix_common.sh
start=$(date +%s)
matrix=$(bash scripts/setup_matrix.sh)  # a failed set-up stops here (set -e)
eval "$matrix"                           # HOST_BPY, ROOT_BPY
bash scripts/build.sh
PYTHON=$(scripts/blender_python.sh)
ROOT_BUILD="build-$OTHER_CODENAME"
in_root() { bash scripts/in_root.sh "$@"; }

echo "== C++ tests (CTest)"
(cd build && ctest --output-on-failure --no-tests=error --timeout 600)

echo "== $OTHER_CODENAME root: module and CLI built with its compiler and libraries"
in_root env ESR_BUILD_DIR="$ROOT_BUILD" bash scripts/build.sh -DESR_BUILD_TESTS=OFF

echo "== Python module and CLI tests ($PYTHON)"
"$PYTHON" -m pytest -p no:cacheprovider -q tests/python
echo "== Python module and CLI tests ($OTHER_CODENAME root's python3)"
in_root env ESR_BUILD_DIR="$ROOT_BUILD" python3 -m pytest -p no:cacheprovider -q tests/python

echo "== the add-on zip, with the modules just tested, one for each Python"
"$PYTHON" build_addon.py --build-dir build --root-build-dir "$ROOT_BUILD"

# One line per Blender from tests/blender/run.py; in the checkout, which the root sees too.
export ESR_MATRIX_SUMMARY="$REPO/build/blender-matrix-summary.txt"
: > "$ESR_MATRIX_SUMMARY"
failed=()
blender_suite() {  # NAME COMMAND...: runs tests/blender, remembering a failure
  local name=$1
  shift
  echo "== Blender tests: $name"
  "$@" || failed+=("$name")
}
PROGRAM=(blender -b --factory-startup -noaudio -P tests/blender/run.py -- tests/blender)
MODULE=(tests/blender/run.py -- tests/blender)
blender_suite "$HOST_CODENAME Blender program" "${PROGRAM[@]}"
blender_suite "bpy module on $HOST_CODENAME" "$HOST_BPY" "${MODULE[@]}"
blender_suite "$OTHER_CODENAME Blender program" \
  in_root env ESR_BUILD_DIR="$ROOT_BUILD" "${PROGRAM[@]}"
blender_suite "bpy module on $OTHER_CODENAME" \
  in_root env ESR_BUILD_DIR="$ROOT_BUILD" "$ROOT_BPY" "${MODULE[@]}"

echo "== Blender test summary"
cat "$ESR_MATRIX_SUMMARY"
runs=$(wc -l < "$ESR_MATRIX_SUMMARY")
if [ ${#failed[@]} -gt 0 ] || [ "$runs" -ne 4 ]; then
  echo "test.sh: FAILED in ${failed[*]:-a Blender that wrote no summary} ($runs of 4 Blenders reported)" >&2
  exit 1
fi
versions=$(awk '{print $2}' "$ESR_MATRIX_SUMMARY" | paste -sd, | sed 's/,/, /g')

echo "== Sanitizers: unit tests and fuzz corpus under ASan and UBSan (build-asan/)"
bash scripts/sanitize.sh

echo "test.sh: all suites passed in $(( $(date +%s) - start )) s (Blender $versions)"
