#!/usr/bin/env bash
# Prints the path of the Python interpreter that Blender runs, derived from Blender's own
# sys.prefix and version (its sys.executable may point at whatever python3 is first on PATH).
set -euo pipefail
BLENDER=${BLENDER:-blender}
line=$("$BLENDER" -b --factory-startup --python-expr \
  "import sys; print('ESR_PY', sys.prefix, '%d.%d' % sys.version_info[:2])" 2>/dev/null | grep '^ESR_PY ' | head -1)
[ -n "$line" ] || { echo "blender_python: could not ask $BLENDER for its Python" >&2; exit 1; }
read -r _ prefix version <<<"$line"
for candidate in "$prefix/bin/python$version" "/usr/bin/python$version"; do
  if [ -x "$candidate" ]; then echo "$candidate"; exit 0; fi
done
echo "blender_python: Blender runs Python $version from $prefix, but no interpreter was found there" >&2
exit 1
