// The evaluation's run cache (scripts/eval-runs.ts): a kept run comes back
// only under the key it was kept with; a change to the settings, the
// reference, the engine or web/src's code is another key; a damaged record
// is reported, with its file, and redone. --cached reports the complete
// seeds from the cache and tracks nothing.
import { spawnSync } from 'node:child_process';
import { mkdtempSync, mkdirSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';

import { completeSeeds, parseOptions } from '../../scripts/eval';
import { cachedRun, keepRun, referenceSha256, runFile, shownPath, sourcesSha256, RUN_FORMAT, type RunCacheKey } from '../../scripts/eval-runs';
import type { Run } from '../../scripts/eval-report';
import { repoRoot } from '../../web/src/engine/load-node';
import type { ReferenceMotion } from '../../web/src/motion/types';

const plaus = { penetrationMeanMm: 1, penetrationMaxMm: 5, floatingMeanMm: 2, skating: 0.1, jitter: 3, unbalanced: null };
const run: Run = {
  clip: 'lift-leg', method: 'gaussian', samples: 1000, seed: 7, success: false, failedFrames: [55, 56], fellAt: 57, frames: 58, seconds: 12.5,
  rollouts: 57000, samplesPerSecond: 4560, retries: 2, hash: 'cd'.repeat(32), mpjpeMm: 61.25, paMpjpeMm: 40, globalMpjpeMm: 90,
  accelErrorMmPerFrame2: 4.5, jointAngleDeg: 6.5, truthMpjpeMm: null, output: plaus, input: { ...plaus, penetrationMaxMm: 0 },
};
function key(over: Partial<RunCacheKey> = {}, settings: Record<string, unknown> = {}): RunCacheKey {
  return {
    format: RUN_FORMAT, clip: 'lift-leg', method: 'gaussian',
    run: { settings: { samples: 1000, seed: 7, saved: 400, costBound: null, ...settings }, engine: { version: 'mocon 0.1.0 / MuJoCo 2.2.2', wasmSha256: 'aa', characterSha256: 'bb', prior: null } },
    character: { gainScale: 2 }, reference: 'cc', prior: null, sources: 'dd', ...over,
  };
}
const dir = (): string => mkdtempSync(join(tmpdir(), 'mocon-eval-runs-'));
function reason(d: string, k: RunCacheKey): string {
  const hit = cachedRun(d, k);
  if (hit.run) throw new Error('expected no run');
  return hit.reason;
}

describe('eval run cache', () => {
  it('gives a kept run back, bit for bit, under its own key only', () => {
    const d = dir();
    expect(cachedRun(d, key())).toEqual({ run: null, reason: 'not in the run cache' });
    keepRun(d, key(), run);
    expect(cachedRun(d, key())).toEqual({ run });
    for (const other of [key({}, { seed: 8 }), key({}, { saved: 20 }), key({ sources: 'de' }), key({ reference: 'cd' }), key({ character: { gainScale: 1 } }),
      key({ method: 'prior', prior: 'ee' }), key({ run: { ...key().run, engine: { ...key().run.engine, wasmSha256: 'ab' } } })]) {
      expect(cachedRun(d, other).run).toBeNull();
    }
  });

  it('names the file and the field of a damaged record, and does not use it', () => {
    const d = dir();
    const path = runFile(d, key());
    keepRun(d, key(), run);
    const text = readFileSync(path, 'utf8');
    writeFileSync(path, text.slice(0, text.length / 2));
    expect(reason(d, key())).toMatch(/seed7-[0-9a-f]{16}\.json: expected a JSON run record/);
    writeFileSync(path, JSON.stringify({ ...JSON.parse(text), format: 'other/1' }));
    expect(reason(d, key())).toMatch(/format: expected 'mocon-eval-run\/1'/);
    writeFileSync(path, JSON.stringify({ ...JSON.parse(text), key: key({ sources: 'ff' }) }));
    expect(reason(d, key())).toMatch(/key: not this run's/);
    writeFileSync(path, JSON.stringify({ ...JSON.parse(text), run: { ...run, seed: 8 } }));
    expect(reason(d, key())).toMatch(/run: expected the fields of a run of lift-leg gaussian N=1000 seed 7/);
    writeFileSync(path, JSON.stringify({ ...JSON.parse(text), run: 'a run' }));
    expect(reason(d, key())).toMatch(/run: expected the fields of a run of lift-leg gaussian N=1000 seed 7$/);
    const { fellAt: _, ...older } = run;
    writeFileSync(path, JSON.stringify({ ...JSON.parse(text), run: older }));
    expect(reason(d, key())).toMatch(/\(it lacks fellAt\)$/);
    writeFileSync(path, JSON.stringify({ ...JSON.parse(text), run: { ...run, success: 'yes' } }));
    expect(reason(d, key())).toMatch(/run: expected the fields/);
  });

  it('changes the sources hash with a TypeScript file under the tree, not with other files or the front end', () => {
    const d = dir();
    mkdirSync(join(d, 'tracking'));
    writeFileSync(join(d, 'tracking/a.ts'), 'export const a = 1;\n');
    writeFileSync(join(d, 'b.ts'), 'export const b = 2;\n');
    const h = sourcesSha256(d);
    expect(h).toMatch(/^[0-9a-f]{64}$/);
    writeFileSync(join(d, 'notes.md'), 'not code');
    mkdirSync(join(d, 'ui'));
    writeFileSync(join(d, 'ui/panel.ts'), 'export const front = 1;\n');
    expect(sourcesSha256(d)).toBe(h);
    writeFileSync(join(d, 'tracking/a.ts'), 'export const a = 2;\n');
    expect(sourcesSha256(d)).not.toBe(h);
  });

  it('changes the reference hash with one bit of one pose', () => {
    const m: ReferenceMotion = { fps: 30, frames: 2, trans: new Float64Array(6), poses: new Float64Array(144).fill(0.25), meta: {} as ReferenceMotion['meta'] };
    const h = referenceSha256(m);
    const poses = m.poses.slice();
    poses[100] = 0.25 + Number.EPSILON;
    expect(referenceSha256({ ...m, poses })).not.toBe(h);
    expect(referenceSha256({ ...m, fps: 60 })).not.toBe(h);
    expect(referenceSha256({ ...m })).toBe(h);
  });

  it('takes --runs only as a directory, and says so of a file or an empty path', () => {
    const d = dir();
    const file = join(d, 'runs.txt');
    writeFileSync(file, 'not a directory');
    expect(() => parseOptions(['--lift-leg', '--runs', file])).toThrow(`--runs: expected a directory, got the file ${file}`);
    expect(() => parseOptions(['--lift-leg', '--runs', ''])).toThrow("--runs: expected a directory, got ''");
    expect(parseOptions(['--lift-leg', '--runs', join(d, 'new')]).runsDir).toBe(join(d, 'new'));
    expect(parseOptions(['--lift-leg']).runsDir).toBeNull();
  });

  it('shows paths inside the base relative to it, others whole', () => {
    expect(shownPath('/a/b/c.json', '/a')).toBe('b/c.json');
    expect(shownPath('/x/c.json', '/a')).toBe('/x/c.json');
    expect(shownPath('/a', '/a')).toBe('/a');
  });

  it('--cached reports seeds 1 … k, those before the first seed that lacks a run, the same for every method', () => {
    const r = (method: Run['method'], seed: number): Run => ({ ...run, method, seed });
    const runs = [1, 2, 3, 5].flatMap((s) => [r('gaussian', s), r('cmaes', s)]).concat(r('gaussian', 4));
    const missing = [{ seed: 4, run: 'lift-leg cmaes N=1000', reason: 'not in the run cache' }, { seed: 6, run: 'lift-leg gaussian N=1000', reason: 'not in the run cache' }];
    const c = completeSeeds(runs, missing, 6);
    expect(c.seeds).toBe(3);
    expect(c.runs.map((x) => `${x.method}${x.seed}`)).toEqual(['gaussian1', 'cmaes1', 'gaussian2', 'cmaes2', 'gaussian3', 'cmaes3']);
    expect(c.lacks).toBe('seed 4 lacks lift-leg cmaes N=1000');
    expect(c.why).toBe('seed 4 lacks lift-leg cmaes N=1000 (not in the run cache)');
    expect(completeSeeds(runs, [], 5)).toMatchObject({ seeds: 5, lacks: '' });
    expect(() => completeSeeds(runs, [{ seed: 1, run: 'lift-leg prior N=1000', reason: 'x.json: run.seed: expected a number' }], 6))
      .toThrow('--cached: no seed has every run in the run cache: seed 1 lacks lift-leg prior N=1000 (x.json: run.seed: expected a number)');
    const d = dir();
    expect(() => parseOptions(['--lift-leg', '--cached'])).toThrow('--cached: needs --runs DIR');
    expect(() => parseOptions(['--lift-leg', '--cached', '--runs', d, '--shard', '0/2'])).toThrow('--cached: reports, and a --shard process tracks');
  });

  it('--cached tracks nothing: a shard keeps seed 1 of 2, the report has seed 1 and says what seed 2 lacks; an empty cache is an error', () => {
    const d = dir();
    const evalArgs = ['tsx', 'scripts/eval.ts', '--quick', '--methods', 'gaussian', '--frames', '0:3', '--seeds', '2', '--workers', '1', '--runs', d, '--out', join(d, 'eval')];
    const evaluate = (...more: string[]) => spawnSync('npx', [...evalArgs, ...more], { cwd: repoRoot, encoding: 'utf8', timeout: 120_000 });
    const shard = evaluate('--shard', '0/2');
    expect(shard.status, shard.stderr).toBe(0);
    const kept = readdirSync(d).filter((f) => f.endsWith('.json'));
    expect(kept).toHaveLength(1);
    const report = evaluate('--cached');
    expect(report.status, report.stderr).toBe(0);
    expect(report.stderr).toContain('eval: --cached: reporting seeds 1–1 of 1–2: seed 2 lacks demo gaussian N=60 (not in the run cache)');
    const json = JSON.parse(readFileSync(join(d, 'eval-robust.json'), 'utf8'));
    expect(json).toMatchObject({ seeds: 1, cachedRuns: 1 });
    expect(json.runs.map((x: Run) => x.seed)).toEqual([1]);
    expect(readFileSync(join(d, 'eval.md'), 'utf8')).toContain('seed 1, K = 20. 1 of the 1 runs were taken from the run cache');
    // nothing was tracked: the cache holds the shard's run only
    expect(readdirSync(d).filter((f) => f.startsWith('demo-'))).toEqual(kept.filter((f) => f.startsWith('demo-')));
    const empty = dir();
    const none = spawnSync('npx', [...evalArgs.slice(0, -4), '--runs', empty, '--out', join(empty, 'eval'), '--cached'], { cwd: repoRoot, encoding: 'utf8', timeout: 120_000 });
    expect(none.status).toBe(1);
    expect(none.stderr).toContain('eval: --cached: no seed has every run in the run cache: seed 1 lacks demo gaussian N=60 (not in the run cache)');
    expect(readdirSync(empty)).toEqual([]);
  }, 240_000);
});
