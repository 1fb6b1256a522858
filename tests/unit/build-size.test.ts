// The size budget `npm run build` reports (the app's own JavaScript ≤ 300 KB gzipped): a real build into a
// temporary directory prints one line with the app's own JavaScript, the
// wasm and onnxruntime gzipped; the figures are those of the files written,
// and the app's own JavaScript is within 300 KB gzipped.
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readdirSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, relative, resolve } from 'node:path';

import { afterAll, describe, expect, it } from 'vitest';

import { OWN_JS_BUDGET_KB, sizeClass, sizeReport } from '../../scripts/size-budget';

const out = mkdtempSync(join(tmpdir(), 'mocon-build-'));
afterAll(() => rmSync(out, { recursive: true, force: true }));

function filesUnder(dir: string): string[] {
  return readdirSync(dir, { withFileTypes: true, recursive: true })
    .filter((d) => d.isFile())
    .map((d) => join(d.parentPath, d.name));
}

describe('size budget', () => {
  it('classifies outputs: wasm and onnxruntime apart from the app', () => {
    expect(sizeClass('assets/index-B0cEHrHD.js')).toBe('own');
    expect(sizeClass('assets/prior.worker-DOSb2F0b.js')).toBe('own');
    expect(sizeClass('assets/onnxruntime-D5AdMaAW.js')).toBe('onnxruntime');
    expect(sizeClass('assets/ort-wasm-simd-threaded-DcHrbrbl.wasm')).toBe('wasm');
    expect(sizeClass('assets/mocon_core-DFDVlhFl.wasm')).toBe('wasm');
    expect(sizeClass('assets/index-CnsZ1jie.css')).toBe('other');
    expect(sizeClass('assets/sort-helper.js')).toBe('own'); // "ort" only as a name of its own
  });

  it('a build prints the report, and its figures are those of the files written', () => {
    const r = spawnSync('npx', ['vite', 'build', '--outDir', out, '--emptyOutDir', '--logLevel', 'warn'],
      { cwd: resolve('.'), encoding: 'utf8', timeout: 120_000 });
    expect(r.status, r.stderr).toBe(0);
    const m = /size budget: app JavaScript ([\d.]+) KB gzipped \(budget (\d+) KB\); wasm ([\d.]+) KB gzipped; onnxruntime ([\d.]+) KB gzipped/
      .exec(r.stdout);
    expect(m, r.stdout).not.toBeNull();
    const [own, budget, wasm, ort] = m!.slice(1).map(Number);
    console.log(m![0]);

    const files = filesUnder(out).map((p) => ({ name: relative(out, p), bytes: readFileSync(p) }));
    const disk = sizeReport(files);
    const kb = (n: number): number => Number((n / 1024).toFixed(1));
    expect(own).toBe(kb(disk.gzip.own));
    expect(wasm).toBe(kb(disk.gzip.wasm));
    expect(ort).toBe(kb(disk.gzip.onnxruntime));
    expect(budget).toBe(OWN_JS_BUDGET_KB);
    // the app's entry and every worker are counted as the app's own
    for (const name of ['index-', 'tracker.worker-', 'sampler.worker-']) {
      expect(disk.own.some((f) => f.file.includes(name)), name).toBe(true);
    }
    expect(disk.gzip.wasm).toBeGreaterThan(100 * 1024); // the MuJoCo core is there
    expect(own).toBeLessThanOrEqual(OWN_JS_BUDGET_KB);
    // the Node-only modules of web/src (cli/, batch/, *-node.ts) never reach the page: vite stubs a node: import out with a warning
    expect(r.stderr + r.stdout).not.toMatch(/externalized for browser compatibility/);
    for (const f of disk.own) expect(readFileSync(join(out, f.file), 'utf8'), f.file).not.toContain('__vite-browser-external');
  }, 180_000);
});
