#!/usr/bin/env bash
# Creates (or reuses) a virtualenv in .cache/ with pinned requirements:
#   scripts/setup-python.sh NAME REQUIREMENTS.txt   -> prints the venv's python
# Rebuilt when the requirements file changes; never touches the system Python.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
name=$1
req=$2
venv="$root/.cache/venv-$name"
stamp="$venv/.requirements.sha256"
want=$(sha256sum "$req" | awk '{print $1}')
if [ ! -x "$venv/bin/python" ] || [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  echo "setup-python: creating $venv from $(basename "$req")" >&2
  rm -rf "$venv"
  python3 -m venv "$venv"
  # no pip cache: it would keep a second copy of torch's ~2.8 GB of wheels
  "$venv/bin/pip" install --quiet --disable-pip-version-check --no-cache-dir -r "$req" >&2
  echo "$want" > "$stamp"
fi
echo "$venv/bin/python"
