#!/usr/bin/env bash
# The one test command: installs what is missing, builds, and runs every test suite
# (C++ unit and regression tests under CTest, the module and CLI tests under Blender's
# Python, the tests inside `blender -b`, and the unit tests and fuzz corpus under ASan and
# UBSan). Exits non-zero when any suite fails or is empty.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash scripts/setup_deps.sh
bash scripts/build.sh
PYTHON=$(scripts/blender_python.sh)

echo "== C++ tests (CTest)"
(cd build && ctest --output-on-failure --no-tests=error --timeout 600)

echo "== Python module and CLI tests ($PYTHON)"
"$PYTHON" -m pytest -p no:cacheprovider -q tests/python

echo "== Blender headless tests"
# The add-on zip that tests/blender/test_addon_package.py installs into a fresh profile.
"$PYTHON" build_addon.py
blender -b --factory-startup -noaudio -P tests/blender/run.py -- tests/blender -q

echo "== Sanitizers: unit tests and fuzz corpus under ASan and UBSan (build-asan/)"
bash scripts/sanitize.sh

echo "test.sh: all suites passed in $(( $(date +%s) - start )) s"
