#!/usr/bin/env bash
# Configures and builds everything (library, CLI, Python module for Blender's Python, tests)
# into build/ in Release. Usage: scripts/build.sh [extra cmake -D options]
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=$(scripts/blender_python.sh)
GENERATOR=()
command -v ninja >/dev/null && GENERATOR=(-G Ninja)
if [ -f build/CMakeCache.txt ] && ! grep -q "^CMAKE_GENERATOR:INTERNAL=${GENERATOR[1]:-Unix Makefiles}$" build/CMakeCache.txt; then
  rm -rf build  # a cache from another generator cannot be reused
fi
cmake -S . -B build "${GENERATOR[@]}" -DCMAKE_BUILD_TYPE=Release -DPython_EXECUTABLE="$PYTHON" "$@" >/dev/null
cmake --build build --parallel "$(nproc)"
echo "build.sh: built with Python $PYTHON"
