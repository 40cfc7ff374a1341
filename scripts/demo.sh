#!/usr/bin/env bash
# The main job: installs what is missing, builds, and prints the quality report of a sample
# (the cow of ../shared/models) from the CLI and from inside headless Blender.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup_deps.sh
bash scripts/build.sh
MODEL=${1:-../shared/models/cow.off}
echo "== esr-remesh --stats $MODEL"
build/bin/esr-remesh --stats "$MODEL"
echo "== the same mesh measured inside blender -b"
blender -b --factory-startup -noaudio --python scripts/blender_stats.py -- "$MODEL" 2>&1 | grep -v "^Blender quit$"
