#!/usr/bin/env bash
# A long fuzz run of the readers and the remesher under ASan and UBSan (build-asan/, as
# scripts/sanitize.sh makes it), for SECONDS seconds in all (default 3600): a fifth to the
# readers, the rest to the remesher, one after the other (the machine may have two cores).
# New inputs gather in build-asan/fuzz-long/<target>/ (kept between runs, so a second run goes
# on where the first stopped); an input that fails is written to build-asan/fuzz-long/ as
# crash-*, leak-*, timeout-* or oom-*, and the run stops there with a non-zero status.
# Usage: scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-3600}
[ -x build-asan/bin/fuzz_remesh ] || { echo "fuzz.sh: build build-asan first (scripts/sanitize.sh)"; exit 2; }
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
out=build-asan/fuzz-long
for target in fuzz_readers fuzz_remesh; do
  mkdir -p "$out/$target"
  [ "$target" = fuzz_readers ] && share=$(( seconds / 5 )) || share=$(( seconds - seconds / 5 ))
  echo "fuzz.sh: $target for $share s"
  "build-asan/bin/$target" -max_total_time="$share" -timeout=60 -max_len=4096 -print_final_stats=1 \
    -artifact_prefix="$out/" "$out/$target" "tests/fuzz/corpus/$target"
done
echo "fuzz.sh: $seconds s, nothing found"
