// Adds up the reports of every suite that scripts/test.sh ran into one line,
// "tests: N passed, N failed[, N skipped]", and a line per suite.
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';

const dir = process.argv[2];
const rows = [];

function junit(name, file) {
  // ctest / pytest junit: <testcase ...> with <failure>/<error>/<skipped> children
  const xml = readFileSync(file, 'utf8');
  const cases = xml.match(/<testcase\b[\s\S]*?(?:\/>|<\/testcase>)/g) ?? [];
  let failed = 0;
  let skipped = 0;
  for (const c of cases) {
    if (/<failure|<error/.test(c) || /status="fail/.test(c)) failed++;
    else if (/<skipped|status="notrun"/.test(c)) skipped++;
  }
  rows.push({ name, passed: cases.length - failed - skipped, failed, skipped });
}

function vitest(name, file) {
  const r = JSON.parse(readFileSync(file, 'utf8'));
  rows.push({
    name,
    passed: r.numPassedTests,
    failed: r.numFailedTests,
    skipped: r.numPendingTests + r.numTodoTests,
  });
}

function playwright(name, file) {
  const s = JSON.parse(readFileSync(file, 'utf8')).stats;
  rows.push({ name, passed: s.expected + s.flaky, failed: s.unexpected, skipped: s.skipped });
}

const readers = { 'native.xml': junit, 'unit.json': vitest, 'training.xml': junit, 'browser.json': playwright };
for (const [file, read] of Object.entries(readers)) {
  const path = join(dir, file);
  if (existsSync(path)) read(file.replace(/\..*/, ''), path);
  else rows.push({ name: file.replace(/\..*/, ''), missing: true });
}

let passed = 0;
let failed = 0;
let skipped = 0;
for (const r of rows) {
  if (r.missing) {
    console.log(`  ${r.name}: not run`);
    continue;
  }
  console.log(`  ${r.name}: ${r.passed} passed, ${r.failed} failed, ${r.skipped} skipped`);
  passed += r.passed;
  failed += r.failed;
  skipped += r.skipped;
}
console.log(`tests: ${passed} passed, ${failed} failed, ${skipped} skipped`);
