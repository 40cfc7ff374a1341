#!/usr/bin/env bash
# Makes the other Debian release's root directory (see matrix_common.sh: a trixie root on a
# Debian 12 host, a bookworm root on a Debian 13 host) with debootstrap, then installs into it,
# through `scripts/setup_deps.sh --root` run inside it, its Blender, compiler, OpenMesh,
# pybind11 and Python. Idempotent: a finished root is reused, and setup_deps.sh does nothing
# when every package is there. The .debs are kept in $ESR_CACHE/apt/<codename>, so a root made
# again downloads nothing.
#
# The mirror is the one the host's own apt sources use (ESR_DEBIAN_MIRROR overrides it).
set -euo pipefail
source "$(dirname "$0")/matrix_common.sh"
[ "$(id -u)" -eq 0 ] || matrix_fail "making a root with debootstrap needs root"

# The first http(s) URI of the host's Debian archive in its apt sources (deb822 or one-line).
host_mirror() {
  local uri
  uri=$(grep -hs -E '^\s*URIs:' /etc/apt/sources.list.d/*.sources \
          | awk '{print $2}' | grep -v -- '-security' | head -1 || true)
  if [ -z "$uri" ]; then
    uri=$(grep -hs -E '^\s*deb\s' /etc/apt/sources.list /etc/apt/sources.list.d/*.list \
            | awk '{print $2}' | grep -v -- '-security' | head -1 || true)
  fi
  echo "$uri"
}

debs="$ESR_CACHE/apt/$OTHER_CODENAME"
mkdir -p "$debs" "$ESR_CACHE/roots"
if [ ! -f "$OTHER_ROOT/.esr-root-complete" ]; then
  mirror=${ESR_DEBIAN_MIRROR:-$(host_mirror)}
  [ -n "$mirror" ] \
    || matrix_fail "no Debian mirror in the host's apt sources; set ESR_DEBIAN_MIRROR"
  command -v debootstrap >/dev/null || {
    echo "setup_root: installing debootstrap"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends debootstrap \
      || { apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
             apt-get install -y -qq --no-install-recommends debootstrap; }
  }
  partial="$OTHER_ROOT.partial"
  rm -rf "$partial"  # what an interrupted run left
  echo "setup_root: debootstrap $OTHER_CODENAME into $OTHER_ROOT from $mirror"
  debootstrap --variant=minbase --cache-dir="$debs" "$OTHER_CODENAME" "$partial" "$mirror" \
    > "$ESR_CACHE/roots/debootstrap-$OTHER_CODENAME.log" 2>&1 \
    || matrix_fail "debootstrap failed; see $ESR_CACHE/roots/debootstrap-$OTHER_CODENAME.log"
  # Name resolution for apt inside the root.
  cp /etc/resolv.conf "$partial/etc/resolv.conf"
  touch "$partial/.esr-root-complete"
  rm -rf "$OTHER_ROOT"
  mv "$partial" "$OTHER_ROOT"
fi
[ "$(debian_codename "$OTHER_ROOT")" = "$OTHER_CODENAME" ] \
  || matrix_fail "$OTHER_ROOT is not a $OTHER_CODENAME root; delete it to make it again"
# Blender lists the mounted file systems from /etc/mtab, which debootstrap does not make.
[ -L "$OTHER_ROOT/etc/mtab" ] || ln -sfn ../proc/self/mounts "$OTHER_ROOT/etc/mtab"

# The host's package list less the C++ test and benchmark libraries, with the root's apt
# downloading into the cache.
log="$ESR_CACHE/roots/setup_deps-$OTHER_CODENAME.log"
ESR_APT_ARCHIVES="$debs" bash "$REPO/scripts/in_root.sh" bash scripts/setup_deps.sh --root \
  > "$log" 2>&1 \
  || { tail -20 "$log" >&2; matrix_fail "installing packages in the root failed (log: $log)"; }
grep '^setup_deps:' "$log"
echo "setup_root: $OTHER_CODENAME root ready in $OTHER_ROOT"
