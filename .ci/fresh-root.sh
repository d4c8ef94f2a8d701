#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Runs a command as a newcomer would: in a minimal Debian 12 root (debootstrap minbase with only
# git and CA certificates), on a clean clone of this repository's committed HEAD, as root.
# A set-up step that the README forgets fails here instead of on a user's machine.
#
#   usage: .ci/fresh-root.sh 'COMMAND'      (COMMAND runs with bash in the clone's top folder)
#   exit status: the command's; 90 when the fresh root cannot be made (the reason is printed).
#
# Needs root and the Debian archive this machine's apt uses. The base root is cached as a
# tarball in ${QUADCERT_FRESH_BASE:-/var/tmp/quadcert-fresh-bookworm.tar}; each run unpacks a
# new copy and removes it afterwards. It never falls back to running outside a fresh root.
set -euo pipefail
(($# == 1)) || { echo "usage: .ci/fresh-root.sh 'COMMAND'" >&2; exit 2; }
cmd=$1
fail() { echo "fresh-root: cannot make the fresh Debian 12 root: $*" >&2; exit 90; }
(($(id -u) == 0)) || fail "must run as root"
repo=$(git -C "$(dirname "$0")/.." rev-parse --show-toplevel) || fail "not in a git repository"
mirror=$(awk '/^URIs:/{print $2; exit}' /etc/apt/sources.list.d/debian.sources 2>/dev/null || true)
[[ -n $mirror ]] || mirror=$(awk '$1 == "deb" {print $2; exit}' /etc/apt/sources.list 2>/dev/null || true)
[[ -n $mirror ]] || fail "no Debian archive in this machine's apt sources"
base=${QUADCERT_FRESH_BASE:-/var/tmp/quadcert-fresh-bookworm.tar}
root=$(mktemp -d /var/tmp/quadcert-fresh-root.XXXXXX)
cleanup() {
  for m in dev/shm dev/pts dev sys proc; do umount -l "$root/$m" 2>/dev/null || true; done
  rm -rf --one-file-system "$root"
}
trap cleanup EXIT
if [[ ! -s $base ]]; then
  if ! command -v debootstrap >/dev/null; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq debootstrap >/dev/null ||
      fail "debootstrap is missing and cannot be installed"
  fi
  echo "fresh-root: making a minimal Debian 12 root (cached in $base)"
  debootstrap --variant=minbase --include=git,ca-certificates bookworm "$root" "$mirror" \
    >"$root.log" 2>&1 || fail "debootstrap failed: $(tail -1 "$root.log")"
  rm -f "$root.log"
  for f in /etc/apt/sources.list.d/debian.sources /etc/apt/sources.list; do
    if [[ -f $f ]]; then mkdir -p "$root$(dirname "$f")" && cp "$f" "$root$f"; fi
  done
  tar -C "$root" -cf "$base.tmp" . && mv "$base.tmp" "$base"
else
  tar -C "$root" -xf "$base" || fail "cannot unpack $base"
fi
cp /etc/resolv.conf "$root/etc/resolv.conf" 2>/dev/null || true
git clone -q "$repo" "$root/root/project" || fail "cannot clone $repo"
mount -t proc proc "$root/proc" || fail "cannot mount /proc"
mount --rbind /dev "$root/dev" || fail "cannot bind-mount /dev"
mount --make-rslave "$root/dev" 2>/dev/null || true
mount -t sysfs sysfs "$root/sys" 2>/dev/null || true
echo "fresh-root: clean clone of $(git -C "$repo" rev-parse --short HEAD) in a fresh Debian 12 root: $cmd"
set +e
chroot "$root" /usr/bin/env -i HOME=/root TERM=dumb LANG=C.UTF-8 DEBIAN_FRONTEND=noninteractive \
  PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
  /bin/bash -c "cd /root/project && $cmd"
rc=$?
echo "fresh-root: exit status $rc"
exit $rc
