#!/usr/bin/env bash
# Real motion data for tests and the demo: three BVH files from Debian's
# `assimp-testmodels` package (CMU mocap 01_01, 01_03: free for research and
# commercial use; Boxing_Toes). The .deb is fetched with `apt-get download`
# (no install), unpacked in a temp dir, the three files are sha256-checked and
# copied into .cache/motion/. Idempotent: when the files are there and match,
# it only hashes them (well under a second).
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
cache="${MOCON_CACHE:-$root/.cache}"
dest="$cache/motion"

say() { printf 'fetch-motion-data: %s\n' "$*"; }
die() { printf 'fetch-motion-data: error: %s\n' "$*" >&2; exit 1; }

# sha256 and file name, as listed in DESIGN.md.
expected=$(cat <<'SUMS'
1d9ee909452ee62784306545cf1fcd634243db1173e0c90cecbed793e50361a8  01_01.bvh
72d3f37de5af9adfc228dda72422cadb8cfc58d1cd8336076241ba115715c87c  01_03.bvh
ad81c1e3bb2349cb8ea5ac5d753b8a199fce9182bf9015bcc45c2f0414bc99af  Boxing_Toes.bvh
SUMS
)

sha_of() { sha256sum "$1" | awk '{print $1}'; }

all_present() {
  local sha name
  while read -r sha name; do
    [ -f "$dest/$name" ] && [ "$(sha_of "$dest/$name")" = "$sha" ] || return 1
  done <<<"$expected"
}

all_present && exit 0

command -v apt-get >/dev/null || die "apt-get not found: put 01_01.bvh, 01_03.bvh, Boxing_Toes.bvh (sha256 in this script) into $dest by hand"
command -v dpkg-deb >/dev/null || die "dpkg-deb not found (package dpkg)"

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
say "apt-get download assimp-testmodels"
if ! (cd "$tmp" && apt-get download -qq assimp-testmodels >/dev/null 2>"$tmp/apt.err"); then
  # The package lists may be missing on a fresh machine: update once and retry.
  say "apt-get update (package lists missing or stale)"
  if [ "$(id -u)" = 0 ]; then apt-get update -qq || true; elif command -v sudo >/dev/null; then sudo apt-get update -qq || true; fi
  (cd "$tmp" && apt-get download -qq assimp-testmodels >/dev/null 2>"$tmp/apt.err") \
    || die "apt-get download assimp-testmodels failed: $(tr '\n' ' ' <"$tmp/apt.err")"
fi
deb=$(ls "$tmp"/assimp-testmodels_*.deb 2>/dev/null | head -n1)
[ -n "$deb" ] || die "apt-get download delivered no assimp-testmodels .deb"
mkdir -p "$tmp/x"
dpkg-deb -x "$deb" "$tmp/x"

mkdir -p "$dest"
while read -r sha name; do
  found=""
  while IFS= read -r f; do
    if [ "$(sha_of "$f")" = "$sha" ]; then found=$f; break; fi
    [ -n "$found" ] || found_bad=$f
  done < <(find "$tmp/x" -type f -name "$name")
  if [ -z "$found" ]; then
    if [ -n "${found_bad:-}" ]; then
      die "checksum mismatch for $name in $(basename "$deb"): expected $sha, got $(sha_of "$found_bad")"
    fi
    die "$(basename "$deb") does not contain $name"
  fi
  cp "$found" "$dest/$name.tmp" && mv "$dest/$name.tmp" "$dest/$name"
  say "$name -> ${dest#"$root"/}/$name"
  unset found_bad
done <<<"$expected"
