#!/usr/bin/env bash
# Configures and builds everything (library, CLI, Python module for Blender's Python, tests)
# in Release into build/, or into $ESR_BUILD_DIR (the other Debian release's root builds into
# its own folder). Usage: scripts/build.sh [extra cmake -D options]
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=$(scripts/blender_python.sh)
GENERATOR=()
command -v ninja >/dev/null && GENERATOR=(-G Ninja)
BUILD_DIR=${ESR_BUILD_DIR:-build}
if [ -f "$BUILD_DIR/CMakeCache.txt" ] && ! grep -q "^CMAKE_GENERATOR:INTERNAL=${GENERATOR[1]:-Unix Makefiles}$" "$BUILD_DIR/CMakeCache.txt"; then
  rm -rf "$BUILD_DIR"  # a cache from another generator cannot be reused
fi
cmake -S . -B "$BUILD_DIR" "${GENERATOR[@]}" -DCMAKE_BUILD_TYPE=Release -DPython_EXECUTABLE="$PYTHON" "$@" >/dev/null
cmake --build "$BUILD_DIR" --parallel "$(nproc)"
echo "build.sh: built into $BUILD_DIR with Python $PYTHON"
