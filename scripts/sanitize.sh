#!/usr/bin/env bash
# The sanitizer suite: the library, the C++ tests and the fuzz targets built by clang with
# AddressSanitizer and UndefinedBehaviorSanitizer into build-asan/ (its own folder: build/ stays
# the release build), then the unit tests and a fixed-seed fuzz run of the readers and the
# remesher from the seed corpus of tests/fuzz. Any sanitizer report fails the run
# (docs/DESIGN.md#sanitizers-and-fuzzing).
# Usage: scripts/sanitize.sh [extra cmake -D options]; for a long fuzz run: scripts/fuzz.sh
set -euo pipefail
cd "$(dirname "$0")/.."
GENERATOR=()
command -v ninja >/dev/null && GENERATOR=(-G Ninja)
if [ -f build-asan/CMakeCache.txt ] && ! grep -q "^CMAKE_GENERATOR:INTERNAL=${GENERATOR[1]:-Unix Makefiles}$" build-asan/CMakeCache.txt; then
  rm -rf build-asan  # a cache from another generator cannot be reused
fi
# -O1: the sanitizers' usual level, several times faster to run than -O0, and the stack traces
# still name every frame
cmake -S . -B build-asan "${GENERATOR[@]}" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DESR_SANITIZE=ON -DESR_BUILD_FUZZERS=ON "$@" >/dev/null
cmake --build build-asan --parallel "$(nproc)" --target esr_unit_tests fuzz_readers fuzz_remesh
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd build-asan && ctest --output-on-failure --no-tests=error -L 'unit|fuzz' --timeout 900)
echo "sanitize.sh: unit tests and fuzz corpus clean under ASan and UBSan"
