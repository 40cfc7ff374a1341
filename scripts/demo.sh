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
ZIP=$(ls -t dist/explicit_remesh-*.zip | head -1)
SAMPLE=${1:-blend_samples/cow.blend}
shift || true
# a scratch profile: the add-on is installed there, never into the user's own
PROFILE=$(mktemp -d)
trap 'rm -rf "$PROFILE"' EXIT
BLENDER_USER_SCRIPTS="$PROFILE/scripts" BLENDER_USER_CONFIG="$PROFILE/config" \
  blender -b "$SAMPLE" -noaudio --python scripts/demo_blender.py -- "$ZIP" "$@" 2>&1 | grep -v "^Blender quit$"
