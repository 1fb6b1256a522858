// npm run eval -- --suite (scripts/eval-suite.ts): its options, its fixed
// window list (held-out windows apart from every span that tunes the tracker
// or trains the prior; every window inside its file) and its table.
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { describe, expect, it } from 'vitest';

import { parseOptions, reportPlace, seedsToRun } from '../../scripts/eval';
import type { Run } from '../../scripts/eval-report';
import { parseNoiseLevels, suiteFileMotion, SUITE_WINDOWS, suiteClips, suiteTables, windowMotion, WINDOW_FRAMES, type SuiteWindow } from '../../scripts/eval-suite';
import { repoRoot } from '../../web/src/engine/load-node';
import { DEMO_FILE, DEMO_FRAMES } from '../../web/src/motion/demo';
import { centreOfMassOf } from '../../web/src/tracking/reference';
import { characterFixture } from './sim-fixture';

describe('eval --suite options', () => {
  it('every window clean and at noise level 2, the tracker at its defaults, 5 seeds, its own section and JSON', () => {
    const o = parseOptions(['--suite']);
    expect(o.suite).not.toBeNull();
    expect(o.clips.map((c) => c.name)).toEqual(SUITE_WINDOWS.flatMap((w) => [w.name, `${w.name}+noise2`]));
    expect(o.seeds).toBe(5);
    expect(o.methods).toEqual([{ name: 'gaussian', budgets: [1000] }]);
    expect(o).toMatchObject({ mode: 'robust', floor: 'contact', lineage: 0.9 });
    const place = reportPlace(o);
    expect(place.json).toMatch(/docs\/eval-suite-robust\.json$/);
    expect(place.begin).toBe('<!-- suite-robust:begin (scripts/eval.ts --suite --mode robust) -->');
    expect(reportPlace(parseOptions([])).json).toMatch(/docs\/eval-robust\.json$/);
  });

  it('--clips names windows, --noise levels; the run cache and --shard as in the other modes', () => {
    const o = parseOptions(['--suite', '--clips', '01_03-walk,lift-leg', '--noise', '0,3', '--seeds', '4']);
    expect(o.clips.map((c) => c.name)).toEqual(['01_03-walk', '01_03-walk+noise3', 'lift-leg', 'lift-leg+noise3']);
    expect(o.clips.map((c) => c.frames)).toEqual([[0, 299], [0, 299], [0, 120], [0, 120]]);
    const dir = mkdtempSync(join(tmpdir(), 'mocon-suite-'));
    try {
      expect(seedsToRun(parseOptions(['--suite', '--runs', dir, '--shard', '1/2']))).toEqual([2, 4]);
      expect(parseOptions(['--suite', '--runs', dir, '--cached']).cachedOnly).toBe(true);
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  });

  it('refuses what does not fit, naming the option', () => {
    expect(() => parseOptions(['--noise', '2'])).toThrow(/--noise: applies to --suite only/);
    expect(() => parseOptions(['--suite', '--lift-leg'])).toThrow(/--suite and --lift-leg/);
    expect(() => parseOptions(['--suite', '--clips', 'demo'])).toThrow(/--clips: unknown suite window 'demo'/);
    expect(() => parseOptions(['--suite', '--noise', '4'])).toThrow(/--noise: expected levels from 0, 1, 2, 3/);
    expect(() => parseNoiseLevels('2,2')).toThrow(/named twice/);
    expect(() => parseNoiseLevels('')).toThrow(/--noise/);
    expect(() => parseOptions(['--suite', '--shard', '0/2'])).toThrow(/--shard: needs --runs DIR/);
  });
});

/** Spans [first, last] (30 Hz frames) of each file that train the prior (scripts/train.sh; no --frames: the whole file). */
function trainingSpans(): { file: string; first: number; last: number }[] {
  const text = readFileSync(resolve(repoRoot, 'scripts/train.sh'), 'utf8');
  const spans = [...text.matchAll(/^pgt \$m\/(\S+)(.*)$/gm)].map((m) => {
    const f = /--frames (\d+):(\d+)/.exec(m[2]);
    return { file: m[1], first: f ? Number(f[1]) : 0, last: f ? Number(f[2]) : Infinity };
  });
  expect(spans.length).toBeGreaterThan(3); // the parse found train.sh's clips
  return spans;
}

const overlaps = (a: { first: number; last: number }, b: { first: number; last: number }): boolean => a.first <= b.last && b.first <= a.last;
// a looped window holds the whole clip (every cycle is it)
const span = (w: SuiteWindow) => ({ file: w.source, first: w.loop ? 0 : w.start, last: w.loop ? Infinity : w.start + w.frames - 1 });

describe('the suite windows', () => {
  it('are named once, 10 s each of the BVH files and the looped DeepMimic walk and run, 5 s of the walker cycles (the lift leg and the other DeepMimic clips: their own length), with at least one held out', () => {
    expect(new Set(SUITE_WINDOWS.map((w) => w.name)).size).toBe(SUITE_WINDOWS.length);
    for (const w of SUITE_WINDOWS) {
      if (w.source.endsWith('.bvh') || w.name === 'deepmimic-walk' || w.name === 'deepmimic-run') expect(w.frames, w.name).toBe(WINDOW_FRAMES);
      else if (w.source.startsWith('deepmimic/walker/')) expect(w.frames, w.name).toBe(150);
      if (w.loop) expect(w.source, w.name).toMatch(/^deepmimic\//);
    }
    // the ones named held out (run, a right turn, the kick, and CMU's walk), and no other
    expect(SUITE_WINDOWS.filter((w) => w.heldOut).map((w) => w.name).sort()).toEqual(['01_03-walk', 'deepmimic-kick', 'deepmimic-run', 'walker-turn_right1']);
    expect(SUITE_WINDOWS.filter((w) => w.heldOut).length).toBeGreaterThanOrEqual(1);
    expect(new Set(SUITE_WINDOWS.map((w) => w.perturbSeed)).size).toBe(SUITE_WINDOWS.length);
  });

  it('held out: no overlap with a tuning window, the demo span the tracker was tuned on, or a span that trains the prior', () => {
    const demo = { file: DEMO_FILE, first: Math.floor((DEMO_FRAMES.start * 30) / 100), last: Math.ceil((DEMO_FRAMES.end * 30) / 100) };
    const tuning = [...SUITE_WINDOWS.filter((w) => !w.heldOut).map(span), demo, ...trainingSpans()];
    for (const w of SUITE_WINDOWS.filter((x) => x.heldOut)) {
      expect(w.source).not.toBe('lift-leg');     // made from the demo
      for (const t of tuning) if (t.file === w.source) expect(overlaps(span(w), t), `${w.name} against ${t.file} ${t.first}–${t.last}`).toBe(false);
      // a DeepMimic clip is held out whole: no tuning window and no training span reads its file
      if (w.source.startsWith('deepmimic/')) expect(tuning.map((t) => t.file), w.name).not.toContain(w.source);
    }
  });

  describe('read from their files', () => {
    const fx = characterFixture();

    it('every window is inside its file and has its frames', () => {
      const com = centreOfMassOf(fx.character(), fx.sim());
      for (const w of SUITE_WINDOWS) {
        const m = windowMotion(w, com);
        expect(m.frames, w.name).toBe(w.frames);
        expect(m.fps).toBe(30);
      }
      // read as the CLI reads it: 01_01's T-pose frame trimmed (a run that starts on it falls within a second)
      expect(windowMotion(SUITE_WINDOWS[0], com).meta.calibration).toEqual({ frames: 1, kept: false });
      // DeepMimic windows: looped ones at 30 Hz from the clip looped at its own rate, the others the whole clip
      for (const w of SUITE_WINDOWS.filter((x) => x.source.startsWith('deepmimic/'))) {
        const m = windowMotion(w, com);
        expect(m.meta.steps.map((s) => s.op), w.name).toEqual(w.loop ? ['loop', 'resample', 'trim'] : ['resample', 'trim']);
        if (!w.loop) expect(suiteFileMotion(w.source as Parameters<typeof suiteFileMotion>[0]).frames, w.name).toBe(w.frames);
        expect(m.meta.retarget?.contacts, w.name).toBeDefined(); // read with the feet kept planted
      }
      expect(() => windowMotion({ ...SUITE_WINDOWS[0], start: 600 }, com)).toThrow(/past the end of 01_01\.bvh \(688 frames at 30 Hz\)/);
    });

    it('a noisy clip is the window perturbed, the same at every load', () => {
      const com = centreOfMassOf(fx.character(), fx.sim());
      const [clean, noisy] = suiteClips(['01_03-walk'], [0, 2]);
      const a = noisy.load(com), b = noisy.load(com), c = clean.load(com);
      expect(a.trans).toEqual(b.trans);
      expect(a.poses).toEqual(b.poses);
      expect(a.trans).not.toEqual(c.trans);
      // measured against the clean window it was made from; the clean clip has no such other motion
      expect(clean.truth).toBeNull();
      expect(noisy.truth!(com).poses).toEqual(c.poses);
    });
  });
});

describe('suite tables', () => {
  const plaus = { penetrationMeanMm: 1, penetrationMaxMm: 5, floatingMeanMm: 2, skating: 0.1, jitter: 3, unbalanced: null };
  const run = (clip: string, seed: number, success: boolean, outJitter: number): Run => ({
    clip, method: 'gaussian', samples: 1000, seed, success, failedFrames: [], fellAt: null, frames: 300, seconds: 10, rollouts: 1,
    samplesPerSecond: 1, retries: 0, hash: 'ab', mpjpeMm: 40, paMpjpeMm: 30, globalMpjpeMm: 50, accelErrorMmPerFrame2: 3, jointAngleDeg: 7,
    truthMpjpeMm: clip.includes('+noise') ? 30 + seed : null,
    output: { ...plaus, jitter: outJitter, penetrationMaxMm: 2 * seed }, input: { ...plaus, jitter: 20 },
  });

  it('success per noise level (all and held out), and a row per window × method × noise with input → output', () => {
    const clips = suiteClips(['01_01-a', '01_03-walk'], [0, 2]);
    const runs = [
      run('01_01-a', 1, true, 4), run('01_01-a', 2, true, 6), run('01_01-a+noise2', 1, false, 9),
      run('01_03-walk', 1, true, 5), run('01_03-walk+noise2', 1, true, 8),
    ];
    const t = suiteTables(runs, clips, []).join('\n');
    expect(t).toContain('| 0 | 2 | 3/3 = 100 % (44–100 %) | 1/1 = 100 % (21–100 %) |');
    expect(t).toContain('| 2 | 2 | 1/2 = 50 % (9–91 %) | 1/1 = 100 % (21–100 %) |');
    expect(t).toContain('| 01_01-a | jumping | no | gaussian | 1000 | 0 | 2/2 = 100 % (34–100 %) | 40.0 | – | 7.0 | 5.0 → 4.0 | 0.100 → 0.100 | 20.00 → 5.00 |');
    // the noisy window's error to the clean one it was made from
    expect(t).toContain('| 01_03-walk | walking | yes | gaussian | 1000 | 2 | 1/1 = 100 % (21–100 %) | 40.0 | 31.0 | 7.0 |');
    expect(() => suiteTables([run('demo', 1, true, 1)], clips, [])).toThrow(/unknown clip 'demo'/);
  });
});
