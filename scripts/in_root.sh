#!/usr/bin/env bash
# Runs a command inside the other Debian release's root (made by setup_root.sh), in the
# checkout's folder:
#
#   bash scripts/in_root.sh python3 -m pytest tests/python
#
# The command runs in a private mount namespace, where /proc, /dev and /sys, the checkout,
# ../shared (the test meshes) and the cache's wheels and venvs are mounted at the same paths
# as on the host, the host's CA certificates for pip beside the root's, and $ESR_APT_ARCHIVES
# (when set) over the root's apt archive folder. The mounts are taken down when the command
# ends, whatever its exit status, and being private they are never seen by the host or by
# another run beside this one. Only ESR_* variables and CI pass into the root's environment.
set -euo pipefail
source "$(dirname "$0")/matrix_common.sh"
[ $# -gt 0 ] || matrix_fail "usage: in_root.sh COMMAND [ARGS...]"
[ -f "$OTHER_ROOT/.esr-root-complete" ] \
  || matrix_fail "no $OTHER_CODENAME root in $OTHER_ROOT: run scripts/setup_root.sh"

if [ -z "${ESR_IN_MOUNT_NAMESPACE:-}" ]; then
  exec env ESR_IN_MOUNT_NAMESPACE=1 unshare --mount --propagation private -- bash "$0" "$@"
fi

mounted=()
unmount_all() {
  local i
  for (( i=${#mounted[@]}-1; i>=0; i-- )); do
    umount -R "${mounted[$i]}" 2>/dev/null || umount -l "${mounted[$i]}" || true
  done
}
trap unmount_all EXIT

# bind_same_path SOURCE PATH: SOURCE (with the mounts below it) at PATH inside the root
bind_same_path() {
  local target="$OTHER_ROOT$2"
  mkdir -p "$target"
  mount --rbind "$1" "$target"
  mounted+=("$target")
}

# The root folder on itself first: inside, "/" is then a mount point as on a booted system,
# which a mount namespace made in there (a root of its own, e.g. on a Debian 13 host run from
# this root) needs.
mount --bind "$OTHER_ROOT" "$OTHER_ROOT"
mounted+=("$OTHER_ROOT")
mount -t proc proc "$OTHER_ROOT/proc"
mounted+=("$OTHER_ROOT/proc")
bind_same_path /dev /dev
bind_same_path /sys /sys
bind_same_path "$REPO" "$REPO"
[ -d "$SHARED" ] && bind_same_path "$SHARED" "$SHARED"
mkdir -p "$ESR_CACHE/wheels" "$ESR_CACHE/venvs"
bind_same_path "$ESR_CACHE/wheels" "$ESR_CACHE/wheels"
bind_same_path "$ESR_CACHE/venvs" "$ESR_CACHE/venvs"
# The certificate authorities pip trusts on the host, for pip in the root: a machine whose
# HTTPS goes through a proxy with its own authority trusts it there, and the root then too.
HOST_CA=${PIP_CERT:-/etc/ssl/certs/ca-certificates.crt}
ROOT_CA=/etc/esr-host-ca-certificates.crt
if [ -f "$HOST_CA" ]; then
  touch "$OTHER_ROOT$ROOT_CA"
  mount --bind -o ro "$HOST_CA" "$OTHER_ROOT$ROOT_CA"
  mounted+=("$OTHER_ROOT$ROOT_CA")
fi
if [ -n "${ESR_APT_ARCHIVES:-}" ]; then
  mkdir -p "$ESR_APT_ARCHIVES"
  bind_same_path "$ESR_APT_ARCHIVES" /var/cache/apt/archives
fi

passed=(PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME=/root
        LANG=C.UTF-8 TERM="${TERM:-dumb}")
[ -f "$HOST_CA" ] && passed+=(PIP_CERT="$ROOT_CA")
while IFS='=' read -r name _; do
  case "$name" in
    ESR_IN_MOUNT_NAMESPACE) ;;  # a root made inside the root gets a namespace of its own
    ESR_*|CI) passed+=("$name=${!name}") ;;
  esac
done < <(env)

cwd=$PWD
case "$cwd" in "$REPO"*) ;; *) cwd=$REPO ;; esac
status=0
chroot "$OTHER_ROOT" /usr/bin/env -i "${passed[@]}" \
  /bin/bash -c 'cd "$0" && exec "$@"' "$cwd" "$@" || status=$?
exit "$status"
