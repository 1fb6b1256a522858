// npm run eval's options and tables (scripts/eval.ts, scripts/eval-report.ts):
// grouping by clip × method × budget, success rates with their intervals,
// the lift-leg table beside Table 5 of Neural MoCon (Huang et al., CVPR 2022, supplementary), sections of docs/eval.md
// replaced without touching the rest, and the option defaults.
import { appendFileSync, copyFileSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

import { describe, expect, it } from 'vitest';

import { BENCH_TRACKING, benchTrackingSection, groupRuns, liftLegTable, rateText, replaceSection, trackingTables, type Run } from '../../scripts/eval-report';
import { parseOptions, progress, reportPlace, sameEngineGuard, seedsToRun } from '../../scripts/eval';
import { runKey } from '../../web/src/batch/run-key';
import { loadCoreNode, wasmDir } from '../../web/src/engine/load-node';
import { DEFAULT_SETTINGS, DEFAULT_WEIGHTS } from '../../web/src/tracking/tracker';
import { ROBUST_STANCE } from '../../web/src/tracking/modes';

const plaus = { penetrationMeanMm: 1, penetrationMaxMm: 5, floatingMeanMm: 2, skating: 0.1, jitter: 3, unbalanced: null };
function run(clip: string, method: Run['method'], samples: number, seed: number, success: boolean): Run {
  return {
    clip, method, samples, seed, success, failedFrames: success ? [] : [12, 13], fellAt: success || seed === 2 ? null : 14, frames: 31, seconds: 10, rollouts: 30 * samples,
    samplesPerSecond: 3 * samples, retries: success ? 0 : 2, hash: 'ab'.repeat(32), mpjpeMm: 40 + seed, paMpjpeMm: 30, globalMpjpeMm: 50,
    accelErrorMmPerFrame2: seed === 1 ? null : 4, jointAngleDeg: 6, truthMpjpeMm: null, output: plaus, input: { ...plaus, penetrationMaxMm: 0, unbalanced: seed === 1 ? null : 0.5 },
  };
}

describe('eval tables', () => {
  const runs = [
    run('demo', 'gaussian', 1000, 1, true), run('demo', 'gaussian', 1000, 2, false),
    run('demo', 'cmaes', 1000, 1, true), run('01_01', 'gaussian', 1000, 1, false), run('demo', 'gaussian', 250, 1, true),
  ];

  it('groups runs by clip, method and budget in the order they came', () => {
    expect(groupRuns(runs).map((g) => `${g.clip}/${g.method}/${g.samples}:${g.runs.length}`)).toEqual([
      'demo/gaussian/1000:2', 'demo/cmaes/1000:1', '01_01/gaussian/1000:1', 'demo/gaussian/250:1',
    ]);
  });

  it('writes success rates with their Wilson intervals', () => {
    expect(rateText([...Array(9).fill(true), false])).toBe('9/10 = 90 % (60–98 %)');
    expect(rateText([...Array(97).fill(true), ...Array(3).fill(false)])).toBe('97/100 = 97 % (92–99 %)');
  });

  it('has one success row and an input and output row per group, no row per run (those are in the JSON), and says what was not run', () => {
    const md = trackingTables(runs, [{ method: 'prior', reason: 'models/prior.onnx not found' }]).join('\n');
    expect(md).toContain('**prior (learned prior (Neural MoCon)) was not run: models/prior.onnx not found.**');
    expect(md).toContain('| demo | gaussian | 1000 | 1/2 = 50 % (9–91 %) | 2/2 | 41.5 | 30.0 | 50.0 | 4.00 | 1000 | 3000 | 10 |');
    expect(md).toContain('| 01_01 | gaussian | 1000 | 0/1 = 0 % (0–79 %) | 0/1 |');
    expect(md.match(/\| demo \| gaussian \| 1000 \| (input|output) \|/g)).toHaveLength(2);
    // unbalanced: the input's, mean over the runs that needed support (seed 1's
    // needed none); the simulated output is not measured
    expect(md).toContain('| demo | gaussian | 1000 | input | 1.0 / 0.0 | 2.0 | 0.100 | 3.00 | 0.500 |');
    expect(md).toContain('| demo | gaussian | 1000 | output | 1.0 / 5.0 | 2.0 | 0.100 | 3.00 | – |');
    expect(md).toContain('more than 5 cm off the body\'s support');
    expect(md).not.toContain('### Runs');
    expect(md).not.toContain('failed at 12, 13');
  });

  it('puts the lift-leg rates beside the paper\'s 97 / 90 / 83 %', () => {
    const lift = [run('lift-leg', 'gaussian', 1000, 1, true), run('lift-leg', 'gaussian', 1000, 2, true), run('lift-leg', 'cmaes', 1000, 1, false)];
    const md = liftLegTable(lift, [{ method: 'prior', reason: 'models/prior.onnx not found' }]).join('\n');
    expect(md).toContain('| prior | Neural MoCon | 97 % | – | not run: models/prior.onnx not found | – | – | – | – | – | – |');
    // falls at: the frames where the runs fell; MPJPE: mean (range) over seeds; penetration: range of the runs' max; skating: output / input
    expect(md).toContain('| cmaes | Liu et al. 2015 | 90 % | 1000 | 0/1 = 0 % (0–79 %) | 0/1 | 14 | 41.0 (41.0) | 5.0 | 0.100 / 0.100 | 10 |');
    expect(md).toContain('| gaussian | Liu et al. 2010 | 83 % | 1000 | 2/2 = 100 % (34–100 %) | 2/2 | – | 41.5 (41.0–42.0) | 5.0 | 0.100 / 0.100 | 10 |');
    expect(liftLegTable([], []).join('\n')).toContain('| gaussian | Liu et al. 2010 | 83 % | – | not asked for (--methods) | – | – | – | – | – | – |');
    for (const line of md.split('\n')) expect(line.split('|')).toHaveLength(13);
  });

  it('renders docs/benchmarks.md\'s copy of the success table from the default mode\'s JSON, between its markers, or says why it cannot', () => {
    const section = benchTrackingSection(JSON.stringify({ command: 'npm run eval -- --seeds 2', seeds: 2, runs }));
    expect(section.startsWith(BENCH_TRACKING.begin + '\n## Tracking quality')).toBe(true);
    expect(section.endsWith('\n' + BENCH_TRACKING.end)).toBe(true);
    expect(section).toContain('Made by `npm run eval -- --seeds 2`; seeds 1–2.');
    expect(section).toContain('| demo | gaussian | 1000 | 1/2 = 50 % (9–91 %) | 2/2 | 41.5 |');
    expect(benchTrackingSection('{"command": "x", "seeds": 2}')).toContain('docs/eval-robust.json could not be read (expected command (string), seeds (integer) and runs (array)): run `npm run eval`.');
    expect(benchTrackingSection('null')).toContain('expected command (string)');
    expect(benchTrackingSection('{')).toMatch(/docs\/eval-robust.json could not be read \(.*JSON.*\)/);
    expect(benchTrackingSection(new Error('ENOENT: no such file'))).toContain('could not be read (ENOENT: no such file)');
    // what npm run eval does to benchmarks.md: its section replaced, the measurements kept
    const bench = `# Benchmarks\n\nmeasured\n\n${benchTrackingSection(new Error('none yet'))}\n`;
    const after = replaceSection(bench, BENCH_TRACKING.begin, BENCH_TRACKING.end, section);
    expect(after).toBe(`# Benchmarks\n\nmeasured\n\n${section}\n`);
  });

  it('replaces its own section of docs/eval.md and leaves the rest, or appends it', () => {
    const md = '# Evaluation\n\nintro\n\n<!-- a -->\nold\n<!-- /a -->\n\n<!-- terrain -->\nkept\n';
    expect(replaceSection(md, '<!-- a -->', '<!-- /a -->', '<!-- a -->\nnew\n<!-- /a -->')).toBe('# Evaluation\n\nintro\n\n<!-- a -->\nnew\n<!-- /a -->\n\n<!-- terrain -->\nkept\n');
    expect(replaceSection('# Evaluation\n', '<!-- b -->', '<!-- /b -->', '<!-- b -->\nx\n<!-- /b -->')).toBe('# Evaluation\n\n<!-- b -->\nx\n<!-- /b -->\n');
  });
});

describe('eval options', () => {
  it('the full run is the method comparison in the robust mode: demo and 01_01, gaussian and cmaes at 1000, the prior at 1000 and 400, 10 seeds', () => {
    const o = parseOptions([]);
    expect(o.mode).toBe('robust');
    expect(o.clips.map((c) => c.name)).toEqual(['demo', '01_01']);
    expect(o.methods).toEqual([{ name: 'gaussian', budgets: [1000] }, { name: 'cmaes', budgets: [1000] }, { name: 'prior', budgets: [1000, 400] }]);
    // the baseline names its ρ: offsets drawn afresh (the paper's SAMCON); the floor where the feet rest
    expect(o).toMatchObject({ lineage: 0, floor: 'contact', saved: 400 });
    expect(o.seeds).toBe(10);
    expect(o.frames).toBeNull();
    expect(o.command).toBe('npm run eval');
    expect(o.outBase).toMatch(/docs\/eval$/);
  });

  it('--quick covers every method on a few frames of the demo', () => {
    const o = parseOptions(['--quick']);
    expect(o.methods.map((m) => m.name)).toEqual(['gaussian', 'cmaes', 'prior']);
    expect(o.clips.map((c) => c.name)).toEqual(['demo']);
    expect(o.frames![1] - o.frames![0]).toBeLessThanOrEqual(15);
    expect(o.outBase).toMatch(/\.cache\/eval-quick\/eval$/);
  });

  it('--lift-leg runs every method on the lift-leg motion, 100 seeds by default', () => {
    const o = parseOptions(['--lift-leg']);
    expect(o.clips.map((c) => c.name)).toEqual(['lift-leg']);
    expect(o.clips[0].frames).toEqual([0, 120]);
    expect(o.seeds).toBe(100);
    expect(o.methods).toEqual([{ name: 'gaussian', budgets: [1000] }, { name: 'cmaes', budgets: [1000] }, { name: 'prior', budgets: [1000] }]);
    expect(parseOptions(['--lift-leg', '--seeds', '3', '--samples', '500']).command).toBe('npm run eval -- --lift-leg --seeds 3 --samples 500');
  });

  it("the character and retry flags override the mode's: Kd in the mass either way, PGS iterations, rollback and retries, with their ranges", () => {
    const robust = parseOptions(['--lift-leg']);
    expect(robust.character).toMatchObject({ gainScale: 2, forceScale: 2, dampingInMass: true, solverIterations: 5 });
    expect(robust).toMatchObject({ rollback: 5, retries: 2 });
    expect(parseOptions(['--lift-leg', '--no-damping-in-mass', '--solver-iterations', '10']).character).toMatchObject({ dampingInMass: false, solverIterations: 10 });
    expect(parseOptions(['--lift-leg', '--mode', 'paper']).character.dampingInMass).toBeUndefined();
    expect(parseOptions(['--lift-leg', '--mode', 'paper', '--damping-in-mass']).character.dampingInMass).toBe(true);
    expect(parseOptions(['--lift-leg', '--rollback', '10', '--retries', '0'])).toMatchObject({ rollback: 10, retries: 0 });
    expect(() => parseOptions(['--lift-leg', '--rollback', '0'])).toThrow(/--rollback/);
    expect(() => parseOptions(['--lift-leg', '--retries', '7'])).toThrow(/--retries/);
  });

  it('--shard i/n splits the seeds between processes that share one --runs DIR: disjoint, covering 1 … M', () => {
    const dir = mkdtempSync(join(tmpdir(), 'mocon-eval-shard-'));
    try {
      expect(seedsToRun(parseOptions(['--lift-leg', '--seeds', '5']))).toEqual([1, 2, 3, 4, 5]);
      const shards = [0, 1, 2].map((i) => seedsToRun(parseOptions(['--lift-leg', '--seeds', '7', '--runs', dir, '--shard', `${i}/3`])));
      expect(shards).toEqual([[1, 4, 7], [2, 5], [3, 6]]);
      expect(shards.flat().sort((a, b) => a - b)).toEqual([1, 2, 3, 4, 5, 6, 7]);
      expect(() => parseOptions(['--lift-leg', '--shard', '0/2'])).toThrow(/--shard: needs --runs DIR/);
      expect(() => parseOptions(['--lift-leg', '--runs', dir, '--shard', '2/2'])).toThrow(/--shard 2\/2: i must be in \[0, 1\]/);
      expect(() => parseOptions(['--lift-leg', '--runs', dir, '--shard', 'half'])).toThrow(/--shard must look like i\/n/);
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  });

  it('a report of each control mode has its own section and JSON, named by the mode, so neither replaces the other', () => {
    const place = (...argv: string[]) => reportPlace(parseOptions(argv));
    expect(place()).toEqual({
      title: 'Tracking per clip, method and sample budget, robust mode', begin: '<!-- eval-robust:begin (scripts/eval.ts --mode robust) -->', end: '<!-- eval-robust:end -->',
      json: expect.stringMatching(/docs\/eval-robust\.json$/),
    });
    expect(place('--mode', 'paper')).toMatchObject({ begin: '<!-- eval-paper:begin (scripts/eval.ts --mode paper) -->', json: expect.stringMatching(/docs\/eval-paper\.json$/) });
    const paper = place('--lift-leg', '--mode', 'paper');
    expect(paper).toMatchObject({ title: "Lift leg (the paper's Table 5), paper mode", begin: '<!-- lift-leg-paper:begin (scripts/eval.ts --lift-leg --mode paper) -->', end: '<!-- lift-leg-paper:end -->', json: expect.stringMatching(/docs\/eval-lift-leg-paper\.json$/) });
    const robust = place('--lift-leg');
    expect(robust).toMatchObject({ title: "Lift leg (the paper's Table 5), robust mode", begin: '<!-- lift-leg-robust:begin (scripts/eval.ts --lift-leg --mode robust) -->', end: '<!-- lift-leg-robust:end -->' });
    expect(robust.json).toMatch(/docs\/eval-lift-leg-robust\.json$/);
    expect(place('--mode', 'robust', '--methods', 'gaussian', '--out', '/tmp/x/e').json).toBe('/tmp/x/e-robust.json');
    // both sections in one file: each report replaces only its own
    const paperSection = `${paper.begin}\npaper\n${paper.end}`;
    let md = replaceSection('# Evaluation\n', paper.begin, paper.end, paperSection);
    md = replaceSection(md, robust.begin, robust.end, `${robust.begin}\nrobust 1\n${robust.end}`);
    md = replaceSection(md, robust.begin, robust.end, `${robust.begin}\nrobust 2\n${robust.end}`);
    expect(md).toContain(paperSection);
    expect(md).toContain('robust 2');
    expect(md).not.toContain('robust 1');
  });

  it('counts the runs and says how long the rest would take at the pace of the runs it tracked, not of those from the cache', () => {
    const step = progress(4);
    expect(step(null)).toBe('[1/4] ');
    expect(step(100)).toBe('[2/4, about 4 min left if the rest are tracked] ');
    expect(step(null)).toBe('[3/4, about 2 min left if the rest are tracked] ');
    expect(step(300)).toBe('[4/4] ');
    expect(progress(3)(9.5)).toBe('[1/3, about 19 s left if the rest are tracked] ');
    const long = progress(300);
    expect(long(216)).toBe('[1/300, about 17.9 h left if the rest are tracked] ');
  });

  it('stops when the wasm file changes between runs: each run key hashes the file again', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'mocon-eval-engine-'));
    const saved = process.env.MOCON_WASM_DIR;
    try {
      for (const f of ['mocon_core.js', 'mocon_core.wasm']) copyFileSync(join(wasmDir(), f), join(dir, f));
      process.env.MOCON_WASM_DIR = dir;
      const core = await loadCoreNode();
      const c = core.buildCharacter();
      const key = () => runKey(core, { samples: 8, seed: 1 }, c.mjcf);
      const wasm = join(dir, 'mocon_core.wasm');
      const sameEngine = sameEngineGuard(wasm);
      sameEngine(await key());
      sameEngine(await key());
      // a rebuild: still a valid module (an empty custom section named "x"), other bytes
      appendFileSync(wasm, Uint8Array.of(0, 2, 1, 0x78));
      const after = await key();
      expect(() => sameEngine(after)).toThrow(`${wasm} changed while the evaluation ran (rebuilt?): stopping`);
      c.free();
    } finally {
      if (saved === undefined) delete process.env.MOCON_WASM_DIR;
      else process.env.MOCON_WASM_DIR = saved;
      rmSync(dir, { recursive: true, force: true });
    }
  });

  it('--gain-scale and --weights set the tracking character and the cost; the paper mode\'s are Table 1 and DEFAULT_WEIGHTS', () => {
    const d = parseOptions(['--mode', 'paper']);
    expect(d.character).toEqual({ substeps: 2 });
    expect(d.weights).toEqual(DEFAULT_WEIGHTS);
    const o = parseOptions(['--lift-leg', '--mode', 'paper', '--gain-scale', '2', '--weights', 'root=5, com=200,balance=5000']);
    expect(o.character).toEqual({ substeps: 2, gainScale: 2 });
    expect(o.weights).toEqual({ ...DEFAULT_WEIGHTS, root: 5, com: 200, balance: 5000 });
    expect(o.command).toBe('npm run eval -- --lift-leg --mode paper --gain-scale 2 --weights root=5, com=200,balance=5000');
    expect(parseOptions(['--mode', 'paper', '--force-scale', '1.5']).character).toEqual({ substeps: 2, forceScale: 1.5 });
    expect(parseOptions(['--methods', 'prior=1000', '--defensive', '0.25']).defensive).toBe(0.25);
    expect(parseOptions([]).defensive).toBe(0);
    expect(() => parseOptions(['--suite', '--defensive', '0.25'])).toThrow(/--defensive: applies to the prior method, got --methods gaussian/);
    expect(() => parseOptions(['--methods', 'prior', '--defensive', '1'])).toThrow(/--defensive/);
    expect(parseOptions(['--suite', '--window', '3']).window).toBe(3);
    expect(() => parseOptions(['--suite', '--window', '11'])).toThrow(/--window/);
    expect(() => parseOptions(['--force-scale', '0'])).toThrow(/--force-scale/);
    expect(parseOptions(['--no-target-velocity', '--gain-scale', '2']).character).toEqual({ targetVelocity: false, gainScale: 2, forceScale: 2, dampingInMass: true, solverIterations: 5 });
    expect(() => parseOptions(['--no-target-velocity=1'])).toThrow(/unknown option '--no-target-velocity=1'/);
  });

  it('--cost-bound sets the failure bound, or turns it off so that only falls fail; the paper mode\'s is the tracker\'s', () => {
    expect(parseOptions(['--mode', 'paper']).costBound).toBe(DEFAULT_SETTINGS.costBound);
    expect(parseOptions([]).costBound).toBe(Infinity);
    expect(parseOptions(['--cost-bound', '60']).costBound).toBe(60);
    expect(parseOptions(['--cost-bound', 'off']).costBound).toBe(Infinity);
  });

  it('--saved sets K, the start states kept per frame, up to the smallest budget; the default is the mode\'s', () => {
    expect(parseOptions(['--mode', 'paper']).saved).toBe(DEFAULT_SETTINGS.saved);
    expect(parseOptions([]).saved).toBe(400);
    expect(parseOptions(['--saved', '200', '--methods', 'gaussian']).saved).toBe(200);
    expect(() => parseOptions(['--saved', '0'])).toThrow(/--saved: must be an integer in \[1, 4096\], got '0'/);
    expect(() => parseOptions(['--saved', '500'])).toThrow(/--saved: expected at most the smallest sample budget \(400\), got 500/);
    // the quick run's 60 samples keep the paper's 20
    expect(parseOptions(['--quick']).saved).toBe(20);
  });

  it('--mode robust sets the gains, weights, cost bound and K of the robust mode; each flag overrides its part', () => {
    const o = parseOptions(['--mode', 'robust', '--methods', 'gaussian']);
    expect(o).toMatchObject({ mode: 'robust', character: { gainScale: 2 }, weights: { ...DEFAULT_WEIGHTS, root: 5, com: 200, balance: 5000, stance: ROBUST_STANCE }, costBound: Infinity, saved: 400 });
    const over = parseOptions(['--mode', 'robust', '--methods', 'gaussian', '--saved', '100', '--gain-scale', '1.5', '--weights', 'com=100', '--cost-bound', '60']);
    expect(over).toMatchObject({ character: { gainScale: 1.5 }, weights: { ...DEFAULT_WEIGHTS, root: 5, com: 100, balance: 5000, stance: ROBUST_STANCE }, costBound: 60, saved: 100 });
    expect(parseOptions(['--mode', 'paper']).character).toEqual({ substeps: 2 });
    expect(parseOptions(['--mode', 'paper'])).toMatchObject({ mode: 'paper', weights: DEFAULT_WEIGHTS, costBound: DEFAULT_SETTINGS.costBound, saved: DEFAULT_SETTINGS.saved });
    expect(parseOptions([])).toMatchObject({ mode: 'robust', character: { gainScale: 2 }, saved: 400 });
    expect(() => parseOptions(['--mode', 'fast'])).toThrow("--mode: one of paper, robust expected, got 'fast'");
    expect(() => parseOptions(['--floor', 'median'])).toThrow("--floor: one of contact, lowest expected, got 'median'");
    expect(parseOptions(['--floor', 'lowest']).floor).toBe('lowest');
  });

  it('names a bad option', () => {
    expect(() => parseOptions(['--gain-scale', '0'])).toThrow(/--gain-scale: must be a number in \(0, 10\], got '0'/);
    expect(() => parseOptions(['--gain-scale', 'x'])).toThrow(/--gain-scale/);
    expect(() => parseOptions(['--weights', 'mass=3'])).toThrow(/--weights: expected NAME=VALUE,… with NAME one of pose, root, effector, balance, com, stance, got 'mass=3'/);
    expect(() => parseOptions(['--weights', 'com=-1'])).toThrow(/--weights: com must be a finite number >= 0/);
    expect(() => parseOptions(['--weights', 'com'])).toThrow(/--weights: expected NAME=VALUE/);
    expect(() => parseOptions(['--smooth', 'yes'])).toThrow(/--smooth: expected one of auto, on, off, got 'yes'/);
    expect(parseOptions([]).smooth).toBe('auto');
    expect(() => parseOptions(['--cost-bound', '0'])).toThrow(/--cost-bound: expected a number > 0 or 'off', got '0'/);
    expect(() => parseOptions(['--cost-bound', 'none'])).toThrow(/--cost-bound/);
    expect(() => parseOptions(['--cost-bound', 'Infinity'])).toThrow(/--cost-bound/);
    expect(() => parseOptions(['--clips', 'demo,nope'])).toThrow(/--clips: unknown clip 'nope' \(expected demo, 01_01\)/);
    expect(() => parseOptions(['--lift-leg', '--clips', 'demo'])).toThrow(/--clips does not apply/);
    expect(() => parseOptions(['--frames', '10:5'])).toThrow(/--frames: B must be greater than A, got '10:5'/);
    expect(() => parseOptions(['--seeds', '0'])).toThrow(/--seeds: must be an integer in \[1, 10000\]/);
    expect(() => parseOptions(['--methods', 'gaussian,foo'])).toThrow(/unknown method 'foo'/);
  });
});
