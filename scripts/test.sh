#!/usr/bin/env bash
# npm test: set up what is missing, build the core, run every suite:
#   native GoogleTest (ctest) · Node unit tests (vitest) · browser tests
#   (Playwright in Debian's Chromium), the quick evaluation — and print one
#   closing count.
# Suites keep running after one fails, so a run shows every failure.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

bash scripts/setup.sh || exit 1
bash scripts/build-core.sh wasm native || exit 1

reports="$root/.cache/test-reports"
rm -rf "$reports" && mkdir -p "$reports"
failed_suites=()

run_suite() { # name, command...
  local name=$1; shift
  echo
  echo "=== $name ==="
  "$@" || failed_suites+=("$name")
}

run_suite typecheck npx tsc --noEmit -p .
run_suite native ctest --test-dir .cache/build/native --output-on-failure --output-junit "$reports/native.xml"
run_suite unit npx vitest run --reporter=default --reporter=json --outputFile.json="$reports/unit.json"
if [ -d tests/training ] && compgen -G "tests/training/test_*.py" >/dev/null; then
  run_suite training bash scripts/test-training.sh "$reports/training.xml"
fi
run_suite eval-quick npx tsx scripts/eval.ts --quick
run_suite browser env PLAYWRIGHT_JSON_OUTPUT_NAME="$reports/browser.json" npx playwright test --reporter=list,json

echo
node scripts/test-summary.mjs "$reports"
if [ ${#failed_suites[@]} -gt 0 ]; then
  echo "failed suites: ${failed_suites[*]}"
  exit 1
fi
