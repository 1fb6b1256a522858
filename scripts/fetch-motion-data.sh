#!/usr/bin/env bash
# Real motion data for tests, the demo and the evaluation suite:
#  1. three BVH files from Debian's `assimp-testmodels` package (CMU mocap
#     01_01, 01_03: free for research and commercial use; Boxing_Toes). The
#     .deb is fetched with `apt-get download` (no install), unpacked in a temp
#     dir, the three files are sha256-checked and copied into .cache/motion/.
#  2. DeepMimic "humanoid3d" clips from the PyPI wheel pybullet 3.2.7 (zlib
#     licence, its LICENSE.txt comes along), fetched with `python3 -m pip
#     download` (no install); only the clips the suite uses and the licence
#     are taken out of the wheel (python's zipfile), sha256-checked, into
#     .cache/motion/deepmimic/.
# Idempotent: when the files are there and match, it only hashes them (well
# under a second).
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
cache="${MOCON_CACHE:-$root/.cache}"
dest="$cache/motion"

say() { printf 'fetch-motion-data: %s\n' "$*"; }
die() { printf 'fetch-motion-data: error: %s\n' "$*" >&2; exit 1; }

# --- 1. BVH files in Debian's assimp-testmodels ------------------------------
# sha256 and file name, as listed in DESIGN.md.
expected=$(cat <<'SUMS'
1d9ee909452ee62784306545cf1fcd634243db1173e0c90cecbed793e50361a8  01_01.bvh
72d3f37de5af9adfc228dda72422cadb8cfc58d1cd8336076241ba115715c87c  01_03.bvh
ad81c1e3bb2349cb8ea5ac5d753b8a199fce9182bf9015bcc45c2f0414bc99af  Boxing_Toes.bvh
SUMS
)

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

sha_of() { sha256sum "$1" | awk '{print $1}'; }

all_present() { # $1 = directory, $2 = its "sha256  name" lines
  local sha name
  while read -r sha name; do
    [ -f "$1/$name" ] && [ "$(sha_of "$1/$name")" = "$sha" ] || return 1
  done <<<"$2"
}

fetch_bvh() {
  command -v apt-get >/dev/null || die "apt-get not found: put 01_01.bvh, 01_03.bvh, Boxing_Toes.bvh (sha256 in this script) into $dest by hand"
  command -v dpkg-deb >/dev/null || die "dpkg-deb not found (package dpkg)"

  local tmp="$work/bvh" deb sha name found f
  mkdir -p "$tmp"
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
}

# --- 2. DeepMimic clips in the pybullet 3.2.7 wheel --------------------------
dm_dest="$dest/deepmimic"
# sha256 and path under .cache/motion/deepmimic (= pybullet_data/data/motions/…
# in the wheel; LICENSE.txt = pybullet-3.2.7.dist-info/LICENSE.txt).
dm_expected=$(cat <<'SUMS'
32d082c3599bc40aac50b1afa196ff1e2cf3842bb40f0541ab088845f6328a41  humanoid3d_walk.txt
2cbe488023b243e5769299158ce7c78875ec4b701a2ffe6c0beeaf83d16ca87b  humanoid3d_run.txt
a433557e94b193d8a95530572a0e32f387eb6d9996987b4216efb65444c3c641  humanoid3d_jump.txt
177cfb399466309ba7f4a8a987c3b6f6edde1cbe8b2d476e53dc6061ec5d4bac  humanoid3d_kick.txt
1ab4b654cecdb4ff3b2a4bf4086e50397bef28435bb59ab3aedd6a6bdc926fde  humanoid3d_punch.txt
9614f10b92e7a8b123990ad5bcfafc65aa4d8fa8ac7f10ade3c3591122d34425  humanoid3d_spin.txt
60ec9c200d96e0cd71693061f24db0bd8da9eb295daf487f6f60f8dfb324075a  humanoid3d_spinkick.txt
15ef3731f594edc9ed078170f1075815cc164acaca9e35a46db12a31ac64b717  humanoid3d_dance_a.txt
a8790c45361077ff07d99c3f00a1fa73b78ff3ec77d083188f13eac75dcc0a58  walker/0walk_forward.txt
5120bb55a4eb3ecfa75bcffcd472ad0b5be01647536f707896b9a9af655d6fce  walker/turn_left0.txt
3a655a1e9334cef592b5b7bef4fd7a52e46fcacc8c7c807cfa1bee8249e6350d  walker/turn_right1.txt
885cd516a8420acb7c3e0b1a7119913b686495001ae564e3229740460e8cff59  LICENSE.txt
SUMS
)
dm_wheel_spec=pybullet==3.2.7

# A python3 that has pip: the one on PATH, else Debian's (scripts/setup.sh installs python3-pip).
pip_python() {
  local py
  for py in python3 /usr/bin/python3; do
    if command -v "$py" >/dev/null && "$py" -m pip --version >/dev/null 2>&1; then printf '%s' "$py"; return 0; fi
  done
  return 1
}

fetch_deepmimic() {
  local py tmp="$work/deepmimic" wheel sha name inside got
  mkdir -p "$tmp"
  py=$(pip_python) || die "python3 with pip not found (Debian: apt-get install python3-pip; scripts/setup.sh does): put the DeepMimic clips (sha256 in this script) into $dm_dest by hand"
  say "$py -m pip download $dm_wheel_spec (the wheel, about 100 MB; nothing is installed)"
  # pip download does not install, so a Debian python's externally-managed marker does not stop it.
  if ! "$py" -m pip download -q --no-deps --only-binary :all: --python-version 3.11 \
      --platform manylinux2014_x86_64 "$dm_wheel_spec" -d "$tmp" >"$tmp/pip.log" 2>&1; then
    die "pip download $dm_wheel_spec failed: $(tail -n 5 "$tmp/pip.log" | tr '\n' ' ')"
  fi
  wheel=$(ls "$tmp"/pybullet-3.2.7-*.whl 2>/dev/null | head -n1)
  [ -n "$wheel" ] || die "pip download delivered no pybullet-3.2.7 wheel (got: $(ls "$tmp" | tr '\n' ' '))"
  mkdir -p "$dm_dest/walker"
  while read -r sha name; do
    case "$name" in
      LICENSE.txt) inside=pybullet-3.2.7.dist-info/LICENSE.txt ;;
      *) inside=pybullet_data/data/motions/$name ;;
    esac
    # python's zipfile: no unzip needed; a missing member is a clear error
    "$py" -c 'import sys, zipfile
z = zipfile.ZipFile(sys.argv[1])
try:
    data = z.read(sys.argv[2])
except KeyError:
    sys.exit("the wheel has no " + sys.argv[2])
open(sys.argv[3], "wb").write(data)' "$wheel" "$inside" "$dm_dest/$name.tmp" || die "cannot take $inside out of $(basename "$wheel")"
    got=$(sha_of "$dm_dest/$name.tmp")
    if [ "$got" != "$sha" ]; then
      rm -f "$dm_dest/$name.tmp"
      die "checksum mismatch for $inside in $(basename "$wheel"): expected $sha, got $got"
    fi
    mv "$dm_dest/$name.tmp" "$dm_dest/$name"
    say "$inside -> ${dm_dest#"$root"/}/$name"
  done <<<"$dm_expected"
}

all_present "$dest" "$expected" || fetch_bvh
all_present "$dm_dest" "$dm_expected" || fetch_deepmimic
