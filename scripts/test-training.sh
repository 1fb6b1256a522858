#!/usr/bin/env bash
# The Python suites (tests/training) in their own pinned virtualenv:
#   scripts/test-training.sh JUNIT.xml
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
py=$(bash "$root/scripts/setup-python.sh" train "$root/training/requirements.txt")
cd "$root"
"$py" -m pytest tests/training -q --junitxml="${1:-.cache/test-reports/training.xml}"
