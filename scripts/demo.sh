#!/usr/bin/env bash
# The main job: installs what is missing, builds the module and the add-on, and remeshes the
# bundled cow sample (with its painted density group) headless in Blender, printing the
# quality report. Usage: scripts/demo.sh [SAMPLE.blend] [--target-vertices N]
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/matrix_common.sh
bash scripts/setup_deps.sh
bash scripts/setup_root.sh  # the zip holds the other Debian release's build too
bash scripts/build.sh
ROOT_BUILD="build-$OTHER_CODENAME"
bash scripts/in_root.sh env ESR_BUILD_DIR="$ROOT_BUILD" bash scripts/build.sh -DESR_BUILD_TESTS=OFF
PYTHON=$(scripts/blender_python.sh)
"$PYTHON" build_addon.py --build-dir build --root-build-dir "$ROOT_BUILD" >/dev/null
ZIP=$(ls -t dist/explicit_remesh-*.zip | head -1)
SAMPLE=${1:-blend_samples/cow.blend}
shift || true
# a scratch profile: the add-on is installed there, never into the user's own
PROFILE=$(mktemp -d)
trap 'rm -rf "$PROFILE"' EXIT
BLENDER_USER_SCRIPTS="$PROFILE/scripts" BLENDER_USER_CONFIG="$PROFILE/config" \
  BLENDER_USER_EXTENSIONS="$PROFILE/extensions" \
  blender -b "$SAMPLE" -noaudio --python scripts/demo_blender.py -- "$ZIP" "$@" 2>&1 \
  | grep -v "^Blender quit$"
