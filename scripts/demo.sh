#!/usr/bin/env bash
# The main job: installs what is missing, builds the module and the add-on, and remeshes the
# bundled cow sample (with its painted density group) headless in Blender, printing the
# quality report. Usage: scripts/demo.sh [SAMPLE.blend] [--target-vertices N]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup_deps.sh
bash scripts/build.sh
PYTHON=$(scripts/blender_python.sh)
"$PYTHON" build_addon.py >/dev/null
SAMPLE=${1:-blend_samples/cow.blend}
shift || true
blender -b "$SAMPLE" -noaudio --python scripts/demo_blender.py -- "$@" 2>&1 | grep -v "^Blender quit$"
