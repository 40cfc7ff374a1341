#!/usr/bin/env bash
# Sets up the four Blenders the add-on is tested in, idempotently, everything cached under
# $ESR_CACHE (see matrix_common.sh):
#   this Debian's Blender program (apt, scripts/setup_deps.sh),
#   the other Debian release's root with its Blender program (scripts/setup_root.sh),
#   PyPI's bpy module for each system's Python, in a venv (scripts/setup_bpy.sh).
# Prints, on stdout, HOST_BPY=<python> and ROOT_BPY=<python> (the root's, a path inside it);
# progress goes to stderr. Any Blender that cannot be set up stops it with an error.
set -euo pipefail
source "$(dirname "$0")/matrix_common.sh"
start=$(date +%s)
bash "$REPO/scripts/setup_deps.sh" >&2
bash "$REPO/scripts/setup_root.sh" >&2
host_bpy=$(bash "$REPO/scripts/setup_bpy.sh")
root_bpy=$(bash "$REPO/scripts/in_root.sh" bash scripts/setup_bpy.sh)
echo "setup_matrix: $HOST_CODENAME host and $OTHER_CODENAME root ready" \
  "in $(( $(date +%s) - start )) s" >&2
echo "HOST_BPY=$host_bpy"
echo "ROOT_BPY=$root_bpy"
