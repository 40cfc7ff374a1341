#!/usr/bin/env bash
# Makes a venv on this system's Debian python3 with Blender as a Python module (PyPI's `bpy`,
# the official builds) and pytest, at the exact versions of scripts/bpy_requirements.txt, and
# prints the venv's python. Run on the host and, through in_root.sh, inside the other
# Debian's root: CPython 3.11 gets bpy 4.5 LTS, 3.13 bpy 5.2 LTS.
#
# Idempotent: the venv is named after the requirements' hash and reused once complete; the
# wheels (bpy's are about 400 MB) are downloaded once into $ESR_CACHE/wheels and installed
# from there. A bpy that cannot be obtained or imported is an error, never a skip.
set -euo pipefail
source "$(dirname "$0")/matrix_common.sh"
REQUIREMENTS="$REPO/scripts/bpy_requirements.txt"
PYTHON=/usr/bin/python3
[ -x "$PYTHON" ] || matrix_fail "$PYTHON is missing: run scripts/setup_deps.sh"
tag=$("$PYTHON" -c 'import sys; print("cp%d%d" % sys.version_info[:2])')
hash=$(sha256sum "$REQUIREMENTS" | cut -c1-12)
VENV="$ESR_CACHE/venvs/$(debian_codename)-$tag-$hash"

if [ ! -f "$VENV/.esr-venv-complete" ]; then
  log="$ESR_CACHE/venvs/$(basename "$VENV").log"
  mkdir -p "$ESR_CACHE/wheels" "$ESR_CACHE/venvs"
  rm -rf "$VENV"
  echo "setup_bpy: $VENV (log $log)" >&2
  {
    "$PYTHON" -m venv "$VENV"
    # Only this file's versions: every dependency is listed there, none is resolved anew.
    "$VENV/bin/pip" download --disable-pip-version-check --no-deps --only-binary=:all: \
      -d "$ESR_CACHE/wheels" -r "$REQUIREMENTS"
    "$VENV/bin/pip" install --disable-pip-version-check --no-index --no-deps \
      --find-links "$ESR_CACHE/wheels" -r "$REQUIREMENTS"
    "$VENV/bin/pip" check
  } > "$log" 2>&1 || { tail -20 "$log" >&2; matrix_fail "could not make the bpy venv (log: $log)"; }
  "$VENV/bin/python" -c "import bpy" > "$log.import" 2>&1 \
    || { cat "$log.import" >&2; matrix_fail "bpy installed in $VENV does not import"; }
  touch "$VENV/.esr-venv-complete"
fi
echo "$VENV/bin/python"
