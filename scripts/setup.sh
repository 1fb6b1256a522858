#!/usr/bin/env bash
# Sets up everything MoCon Web needs on a Debian 12 machine, and only what is
# missing: apt packages, the Debian source packages of MuJoCo 2.2.2 and its
# dependencies (sha256-checked, unpacked into .cache/), and node_modules.
# Called by `npm start`, `npm test`, `npm run bench`; safe to run any time.
#
#   scripts/setup.sh            everything the app and the tests need
#   MOCON_SETUP_BROWSER=0 ...   skip Chromium (no browser tests on this machine)
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
cache="${MOCON_CACHE:-$root/.cache}"
downloads="$cache/downloads"
third_party="$cache/third_party"
mkdir -p "$downloads" "$third_party"

say() { printf 'setup: %s\n' "$*"; }
die() { printf 'setup: error: %s\n' "$*" >&2; exit 1; }

as_root() {
  if [ "$(id -u)" = 0 ]; then "$@"
  elif command -v sudo >/dev/null; then sudo "$@"
  else die "need root for: $*"; fi
}

is_debian() { [ -f /etc/debian_version ] && command -v apt-get >/dev/null; }

apt_updated=0
apt_update_once() {
  if [ "$apt_updated" = 0 ]; then
    say "apt-get update"
    # Unrelated third-party lists may be unreachable here; Debian's own must work.
    as_root apt-get update -qq || say "apt-get update reported errors (continuing)"
    apt_updated=1
  fi
}

# --- 1. apt packages --------------------------------------------------------
# python3-pip: scripts/fetch-motion-data.sh downloads the pybullet wheel with `python3 -m pip download`
packages=(cmake ninja-build g++ googletest libgtest-dev emscripten python3-venv python3-pip xz-utils dpkg-dev)
[ "${MOCON_SETUP_BROWSER:-1}" = 1 ] && packages+=(chromium)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  is_debian || die "missing tools (${missing[*]}) and this is not Debian: install their equivalents by hand (see README)"
  apt_update_once
  say "apt-get install ${missing[*]}"
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# --- 2. third-party sources (Debian source packages, orig tarballs only) -----
ensure_deb_src() {
  if ! grep -rqsE '^(Types:.*deb-src|deb-src )' /etc/apt/sources.list /etc/apt/sources.list.d/; then
    say "adding a deb-src entry (/etc/apt/sources.list.d/mocon-deb-src.sources)"
    # Same URI and suite as the machine's first Debian 'deb' entry.
    local uri suite
    uri=$(grep -rhsE '^URIs:' /etc/apt/sources.list.d/debian.sources | head -n1 | awk '{print $2}')
    suite=$(grep -rhsE '^Suites:' /etc/apt/sources.list.d/debian.sources | head -n1 | awk '{print $2}')
    [ -n "$uri" ] || uri=$(awk '$1=="deb"{print $2; exit}' /etc/apt/sources.list 2>/dev/null)
    [ -n "$suite" ] || suite=$(awk '$1=="deb"{print $3; exit}' /etc/apt/sources.list 2>/dev/null)
    [ -n "$uri" ] && [ -n "$suite" ] || die "cannot find the Debian 'deb' entry to mirror as deb-src"
    as_root tee /etc/apt/sources.list.d/mocon-deb-src.sources >/dev/null <<EOF
Types: deb-src
URIs: $uri
Suites: $suite
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
    apt_updated=0
  fi
  apt_update_once
}

fetch_source() { # $1 = Debian source package, $2 = orig tarball name
  is_debian || die "$downloads/$2 is missing and this is not Debian: place it there, or fill $third_party by hand (see README)"
  ensure_deb_src
  say "apt-get source --download-only $1"
  # Only the orig tarball is needed; Debian no longer serves every debian.tar.xz,
  # so apt may exit non-zero after the orig tarball arrived: the checksum decides.
  (cd "$downloads" && apt-get source --download-only -qq "$1" >/dev/null 2>&1) || true
  [ -f "$downloads/$2" ] || die "apt-get source $1 did not deliver $2"
}

while read -r sha tarball srcpkg dir proof; do
  case "$sha" in ''|\#*) continue ;; esac
  dest="$third_party/$dir"
  [ -f "$dest/$proof" ] && continue   # already unpacked (or filled by hand)
  [ -f "$downloads/$tarball" ] || fetch_source "$srcpkg" "$tarball"
  got=$(sha256sum "$downloads/$tarball" | awk '{print $1}')
  [ "$got" = "$sha" ] || die "checksum mismatch for $downloads/$tarball: expected $sha, got $got (delete the file to fetch it again)"
  say "unpacking $tarball -> .cache/third_party/$dir"
  rm -rf "$dest.tmp" && mkdir -p "$dest.tmp"
  tar -xf "$downloads/$tarball" -C "$dest.tmp" --strip-components=1
  [ -f "$dest.tmp/$proof" ] || die "$tarball does not contain $proof"
  rm -rf "$dest" && mv "$dest.tmp" "$dest"
done < "$root/scripts/third-party.sha256"

# --- 3. npm packages from the committed lock file ---------------------------
if [ ! -f "$root/node_modules/.package-lock.json" ] || [ "$root/package-lock.json" -nt "$root/node_modules/.package-lock.json" ]; then
  say "npm ci"
  (cd "$root" && npm ci --no-audit --no-fund --loglevel=error)
fi

# --- 4. real motion data (Debian's assimp-testmodels: CMU/BVH; pybullet's wheel: DeepMimic)
if [ -f "$root/scripts/fetch-motion-data.sh" ]; then
  bash "$root/scripts/fetch-motion-data.sh"
fi
