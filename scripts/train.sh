#!/usr/bin/env bash
# npm run train: models/prior.onnx + prior.json from scratch (docs/prior.md).
#   1. pseudo ground truth with `npx mocon pseudo-gt` into .cache/prior-data/
#      (complete files are skipped, so a rerun only does what is missing)
#   2. training/train.py (config: training/config.json)
#   3. training/export.py (ONNX, checked against PyTorch in onnxruntime)
# MOCON_PGT_WORKERS (default 2) sets the pseudo-gt worker threads.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/setup.sh
bash scripts/build-core.sh wasm
py=$(bash scripts/setup-python.sh train training/requirements.txt)

# Clip paths are relative to the repository: they name the files and seed the noise.
m=.cache/motion
out=.cache/prior-data
pgt() { npx mocon pseudo-gt "$@" --mirror --seed 1 --workers "${MOCON_PGT_WORKERS:-2}" --quiet; }
# Held out: the demo's span of Boxing_Toes (source frames 200-1700 = 30 Hz frames 60-510).
pgt $m/Boxing_Toes.bvh --out $out/val-boxing-demo --frames 60:510
pgt $m/01_01.bvh --out $out/train-01_01
# 01_03 climbs playground equipment that is not in the scene (its root is far higher at 4-11 s and 21-26 s): only its spans on the ground
pgt $m/01_03.bvh --out $out/train-01_03-a --frames 0:120
pgt $m/01_03.bvh --out $out/train-01_03-b --frames 360:630
pgt $m/Boxing_Toes.bvh --out $out/train-boxing-a --frames 0:60
pgt $m/Boxing_Toes.bvh --out $out/train-boxing-b --frames 510:920

cd training
"$py" train.py --config config.json
"$py" export.py
