#!/usr/bin/env bash
# Builds the C++ core from wasm/ (incremental; ninja does nothing when nothing
# changed):  scripts/build-core.sh [wasm] [native]   (default: both)
#   wasm   -> .cache/build/wasm/mocon_core.{js,wasm}   (emscripten)
#   native -> .cache/build/native/{mocon_native,mocon_native_tests}   (g++)
# and web/src/engine/{mc,contract}.ts from the C header (scripts/gen-contract.mjs).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(wasm native)

# The TypeScript side of the C ABI, from wasm/include/mocon.h (rewritten only
# when the header changed it; committed, so tsc and vite work before a build).
node "$root/scripts/gen-contract.mjs" ts

for t in "${targets[@]}"; do
  out="$root/.cache/build/$t"
  case "$t" in
    native)
      [ -f "$out/build.ninja" ] || cmake -S "$root/wasm" -B "$out" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
      ;;
    wasm)
      # Debian's emscripten finds acorn there, not under NodeSource's Node.
      export NODE_PATH="${NODE_PATH:+$NODE_PATH:}/usr/share/nodejs"
      [ -f "$out/build.ninja" ] || emcmake cmake -S "$root/wasm" -B "$out" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
      ;;
    *) echo "build-core: unknown target '$t' (wasm | native)" >&2; exit 2 ;;
  esac
  echo "build-core: $t"
  # progress lines dropped; with pipefail a failing build fails the script
  ninja -C "$out" | sed -E '/^\[[0-9]+\/[0-9]+\] /d'
done
