# Sourced by the scripts that set up and use the Blender test matrix (setup_root.sh,
# in_root.sh, setup_bpy.sh, setup_matrix.sh, test.sh). Defines where everything is cached and
# which Debian release the second system is:
#
#   ESR_CACHE            one folder outside the checkout for everything downloaded or made
#                        (default /var/cache/explicit-remesh): the root, .debs, wheels, venvs
#   HOST_CODENAME        the Debian release of the system this runs on (bookworm or trixie;
#                        inside the root, the root's)
#   OTHER_CODENAME       the other one; its root holds the other Blender and Python
#   OTHER_ROOT           $ESR_CACHE/roots/$OTHER_CODENAME, made by setup_root.sh
#   REPO                 the checkout; SHARED, its ../shared (test meshes), when present
#
# Debian 12 runs Blender 3.4 on Python 3.11, Debian 13 Blender 4.3 on Python 3.13: with one
# system of each kind both CPython ABIs the add-on ships are built and tested with their own
# compilers and libraries.

ESR_CACHE=${ESR_CACHE:-/var/cache/explicit-remesh}
export ESR_CACHE
REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
SHARED=$(cd "$REPO/.." && pwd)/shared

matrix_fail() {
  echo "$(basename "$0"): error: $*" >&2
  exit 1
}

# The release of the system this runs on, from /etc/debian_version ("12.11", "13.1", or a
# testing name such as "trixie/sid").
debian_codename() {
  local version
  version=$(cat "${1:-}/etc/debian_version" 2>/dev/null) \
    || matrix_fail "${1:-}/etc/debian_version is missing: this is not a Debian system"
  case "$version" in
    12.*|bookworm*) echo bookworm ;;
    13.*|trixie*) echo trixie ;;
    *) matrix_fail "Debian $version is neither 12 (bookworm) nor 13 (trixie)" ;;
  esac
}

HOST_CODENAME=$(debian_codename)
case "$HOST_CODENAME" in
  bookworm) OTHER_CODENAME=trixie ;;
  trixie) OTHER_CODENAME=bookworm ;;
esac
OTHER_ROOT="$ESR_CACHE/roots/$OTHER_CODENAME"
