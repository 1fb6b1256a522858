// Offsets that follow their lineage (TrackSettings.lineage, docs/tracking.md):
// the distribution's formula, what the tracker hands it, determinism over
// worker counts, the smoother output it is for, and the settings it refuses;
// and offsets held over sampling windows (TrackSettings.window).
import { execFile } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { promisify } from 'node:util';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';

import { RECORD, TARGET_DOF, type Character } from '../../web/src/engine/core';
import { loadCoreNode, repoRoot } from '../../web/src/engine/load-node';
import { demoMotion } from '../../web/src/motion/demo';
import { SamplerPool } from '../../web/src/tracking/pool';
import { spawnNodeWorker } from '../../web/src/tracking/pool-node';
import { makeReference, type TrackingReference } from '../../web/src/tracking/reference';
import {
  DEFAULT_LINEAGE,
  DEFAULT_STD, DEFAULT_WEIGHTS, distributionSampler, gaussianAroundReference, MAX_WINDOW, resultHash, track,
  type FrameSampler, type PhysicalMotion, type TrackSettings,
} from '../../web/src/tracking/tracker';
import { parseLineage, trackSettings } from '../../web/src/cli/track';

const demo = resolve(repoRoot, '.cache/motion/Boxing_Toes.bvh');
const init = { type: 'init', joints: null, options: {}, maxStarts: 8, maxKeep: 8, weights: DEFAULT_WEIGHTS } as const;

let ch: Character;
let ref: TrackingReference;
beforeAll(async () => {
  const core = await loadCoreNode();
  ch = core.buildCharacter();
  const sim = ch.simulate();
  ref = makeReference(demoMotion(readFileSync(demo, 'utf8')), ch, sim);
  sim.free();
});
afterAll(() => ch.free());

async function withPool<T>(workers: number, f: (pool: SamplerPool) => Promise<T>): Promise<T> {
  const pool = await SamplerPool.create(workers, spawnNodeWorker, init);
  try {
    return await f(pool);
  } finally {
    pool.close();
  }
}

/** Mean squared second difference of the output's joint quaternions per frame: how rough the motion is. */
function qposRoughness(m: PhysicalMotion): number {
  let sum = 0;
  let n = 0;
  for (let f = 1; f + 1 < m.frames; f++) {
    for (let i = 7; i < m.nq; i++) {
      const a = m.qpos[(f + 1) * m.nq + i] - 2 * m.qpos[f * m.nq + i] + m.qpos[(f - 1) * m.nq + i];
      sum += a * a;
      n++;
    }
  }
  return sum / n;
}

describe('lineage: the Gaussian around the reference', () => {
  const k = 3;
  const lineage = Float64Array.from({ length: k * TARGET_DOF }, (_, i) => Math.sin(i + 1) * 0.2);
  const sigma = (): Float64Array => {
    const one = new Float64Array(TARGET_DOF);
    ref.description.joints.forEach((j, i) => one.set(DEFAULT_STD[j.name] ?? [0, 0, 0], 3 * i));
    return Float64Array.from({ length: k * TARGET_DOF }, (_, i) => one[i % TARGET_DOF]);
  };

  it('at ρ = 0 is mean 0 and the per-joint std, whatever the lineage', async () => {
    const { mean, std } = await gaussianAroundReference()(ref, 5, new Float64Array(0), k, lineage);
    expect(Array.from(mean)).toEqual(new Array(k * TARGET_DOF).fill(0));
    expect(Array.from(std)).toEqual(Array.from(sigma()));
  });

  it('at ρ has mean ρ × the lineage and std σ √(1 − ρ²): the same spread over a run', async () => {
    const { mean, std } = await gaussianAroundReference(DEFAULT_STD, 0.9)(ref, 5, new Float64Array(0), k, lineage);
    expect(Array.from(mean)).toEqual(Array.from(lineage, (x) => 0.9 * x));
    const s = sigma();
    std.forEach((v, i) => expect(v).toBeCloseTo(s[i] * Math.sqrt(1 - 0.81), 15));
    // stationary: ρ² σ² + (1 − ρ²) σ² = σ²
    std.forEach((v, i) => expect(0.81 * s[i] ** 2 + v ** 2).toBeCloseTo(s[i] ** 2, 15));
  });

  it('refuses a ρ outside [0, 0.99]', () => {
    for (const rho of [-0.1, 1, 1.5, Number.NaN]) expect(() => gaussianAroundReference(DEFAULT_STD, rho)).toThrow(/^lineage: a number in \[0, 0\.99\] expected/);
  });
});

describe('lineage: the tracker', () => {
  const small: Partial<TrackSettings> = { samples: 48, saved: 6, seed: 11, first: 0, last: 20 };

  it('hands the sampling, per start state, the offset of the kept sample that made it (zeros at the first frame)', async () => {
    const seen: { lineage: Float64Array; kept: Float64Array[] }[] = [];
    const inner = distributionSampler(gaussianAroundReference());
    const spy: FrameSampler = async (job) => {
      const out = await inner(job);
      // the tracker keeps the `saved` best, ties by sample id
      const kept = [...out.records].sort((a, b) => a[RECORD.cost] - b[RECORD.cost] || a[RECORD.sample] - b[RECORD.sample]).slice(0, 6);
      seen.push({ lineage: job.lineage.slice(), kept: kept.map((r) => r.slice(RECORD.offset, RECORD.offset + TARGET_DOF)) });
      return out;
    };
    const m = await withPool(1, (pool) => track(ref, pool, { ...small, last: 6, costBound: Infinity }, { sampler: spy }));
    expect(m.stats.retries).toBe(0);
    expect(seen.length).toBe(6);
    expect(Array.from(seen[0].lineage)).toEqual(new Array(TARGET_DOF).fill(0));
    for (let t = 1; t < seen.length; t++) {
      const rows = seen[t].lineage.length / TARGET_DOF;
      expect(rows).toBe(6);
      for (let i = 0; i < rows; i++) expect(Array.from(seen[t].lineage.subarray(i * TARGET_DOF, (i + 1) * TARGET_DOF))).toEqual(Array.from(seen[t - 1].kept[i]));
    }
    expect(seen[3].lineage.some((x) => x !== 0)).toBe(true);
  });

  it('at ρ = 0.9 gives the same bits on 1 and 2 workers, another run than ρ = 0, and a smoother output', async () => {
    const run = (workers: number, lineage: number): Promise<PhysicalMotion> => withPool(workers, (pool) => track(ref, pool, { ...small, lineage }));
    const afresh = await run(1, 0);
    const one = await run(1, 0.9);
    expect(one.settings.lineage).toBe(0.9);
    expect(await resultHash(await run(2, 0.9))).toBe(await resultHash(one));
    expect(await resultHash(one)).not.toBe(await resultHash(afresh));
    // measured 6.7e-5 against 2.4e-4 (3.6×) on these 20 frames
    expect(qposRoughness(one)).toBeLessThan(0.5 * qposRoughness(afresh));
  });

  it('refuses a lineage beside a prior (a distribution of its own) or another method, naming the setting', async () => {
    await withPool(1, async (pool) => {
      await expect(track(ref, pool, { ...small, lineage: 0.9 }, { distribution: gaussianAroundReference() })).rejects.toThrow(/^lineage 0\.9: applies to the tracker's own Gaussian sampling/);
      const sampler = distributionSampler(gaussianAroundReference());
      await expect(track(ref, pool, { ...small, lineage: 0.5 }, { sampler })).rejects.toThrow(/^lineage 0\.5: applies to the tracker's own Gaussian sampling/);
      await expect(track(ref, pool, { ...small, lineage: 1 })).rejects.toThrow(/^lineage: a number in \[0, 0\.99\] expected, got 1$/);
    });
  });
});

describe('lineage: mocon track --lineage', () => {
  const run = promisify(execFile);
  const cli = resolve(repoRoot, 'bin/mocon.js');
  const dir = mkdtempSync(join(tmpdir(), 'mocon-lineage-'));

  it('parses ρ in [0, 0.99]; absent is DEFAULT_LINEAGE (0.9) with Gaussian sampling, 0 beside a prior', () => {
    expect(parseLineage(undefined)).toBe(0);
    expect(DEFAULT_LINEAGE).toBe(0.9);
    expect(parseLineage('0.9')).toBe(0.9);
    expect(trackSettings({ samples: '1000', seed: '1', lineage: '0.5' }, 1).settings.lineage).toBe(0.5);
    expect(trackSettings({ samples: '1000', seed: '1' }, 1).settings.lineage).toBe(DEFAULT_LINEAGE);
    expect(trackSettings({ samples: '1000', seed: '1' }, 1, false).settings.lineage).toBe(0);
    for (const bad of ['1', '-0.2', 'x', '', ' ']) expect(() => parseLineage(bad)).toThrow(`--lineage: must be a number in [0, 0.99], got '${bad}'`);
  });

  it('tracks with it under Gaussian sampling and says so; beside the prior it is an error that writes nothing', async () => {
    const out = join(dir, 'smooth.npz');
    const { stderr } = await run('node', [cli, 'track', demo, '--out', out, '--samples', '40', '--saved', '4', '--frames', '0:3', '--workers', '1', '--quiet', '--no-prior', '--lineage', '0.9']);
    expect(stderr).toMatch(/^sampling: Gaussian around the reference, offsets following their lineage \(ρ 0\.9\)$/m);
    const prior = resolve(repoRoot, 'models/prior.onnx');
    const refused = join(dir, 'refused.npz');
    await expect(run('node', [cli, 'track', demo, '--out', refused, '--samples', '40', '--saved', '4', '--frames', '0:3', '--workers', '1', '--quiet', '--prior', prior, '--lineage', '0.9']))
      .rejects.toMatchObject({ code: 1, stderr: expect.stringMatching(/--lineage 0\.9: applies to Gaussian sampling, not to the prior .*: add --no-prior/) });
    expect(() => readFileSync(refused)).toThrow(/ENOENT/);
  });
});

// Sampling windows (TrackSettings.window): offsets drawn at a window's first
// frame and held over it, every sample going on from its own end state inside
// it, the saved states chosen at its end; a rollback starts a fresh window.
const windowed = { samples: 48, saved: 6, seed: 4, first: 0, last: 9, lineage: 0.9 };
// inside a window all samples (doubled per retry) are start states
const windowInit = { type: 'init', joints: null, options: {}, maxStarts: 4 * windowed.samples, maxKeep: 4 * windowed.samples, weights: DEFAULT_WEIGHTS } as const;

interface Call { frame: number; starts: number; keep: number; samples: number; mean: Float64Array; std: Float64Array; offsets: Float64Array[] }

/** Tracks with `settings` on `workers` workers, recording what each frame asked the pool for and the offsets it got back. */
async function traced(workers: number, settings: Partial<TrackSettings>) {
  const pool = await SamplerPool.create(workers, spawnNodeWorker, windowInit);
  const calls: Call[] = [];
  const runFrame = pool.runFrame.bind(pool);
  pool.runFrame = async (frame, ranges) => {
    const results = await runFrame(frame, ranges);
    const offsets = results.flatMap((r) => Array.from({ length: r.records.length / pool.recordSize }, (_, i) =>
      r.records.slice(i * pool.recordSize + RECORD.offset, i * pool.recordSize + RECORD.offset + TARGET_DOF)));
    calls.push({ frame: frame.frame, starts: frame.starts, keep: frame.keep, samples: ranges.reduce((s, [, n]) => s + n, 0), mean: frame.mean, std: frame.std, offsets });
    return results;
  };
  try {
    const result = await track(ref, pool, settings);
    return { result, calls, hash: await resultHash(result) };
  } finally {
    pool.close();
  }
}

const zero = (a: Float64Array): boolean => a.every((x) => x === 0);
const rowOf = (a: Float64Array, i: number): number[] => Array.from(a.subarray(i * TARGET_DOF, (i + 1) * TARGET_DOF));

describe('sampling windows', () => {
  it('draws offsets at a window\'s first frame and holds them over it; the saved states are chosen at its end', async () => {
    const { calls, result } = await traced(1, { ...windowed, window: 3 });
    expect(result.frames).toBe(10);
    expect(calls.map((c) => c.frame)).toEqual([1, 2, 3, 4, 5, 6, 7, 8, 9]);
    for (const [i, c] of calls.entries()) {
      const first = i % 3 === 0;
      expect(zero(c.std)).toBe(!first);
      expect(c.samples).toBe(windowed.samples);
      // a window's first frame: from the K saved states (the run's first frame: its one start state), K kept
      // inside: every end state of the frame before goes on, once, and all are kept
      expect(c.starts).toBe(first ? (i === 0 ? 1 : windowed.saved) : windowed.samples);
      expect(c.keep).toBe(first ? windowed.saved : windowed.samples);
      if (first) continue;
      // each held offset is one the frame before made, and its sample ran with it unchanged
      const before = new Set(calls[i - 1].offsets.map((o) => Array.from(o).join()));
      for (let s = 0; s < c.starts; s++) expect(before.has(rowOf(c.mean, s).join())).toBe(true);
      expect(c.offsets.length).toBe(windowed.samples);
      const means = new Set(Array.from({ length: c.starts }, (_, s) => rowOf(c.mean, s).join()));
      for (const o of c.offsets) expect(means.has(Array.from(o).join())).toBe(true);
    }
  });

  it('gives the same bits on 1 and 2 workers, and another result than choosing every frame', async () => {
    const one = await traced(1, { ...windowed, window: 3 });
    expect((await traced(2, { ...windowed, window: 3 })).hash).toBe(one.hash);
    expect((await traced(1, windowed)).hash).not.toBe(one.hash);
  });

  it('starts a fresh window where a rollback lands: a failure is not replayed with the offsets held from before', async () => {
    // a cost bound this low fails frames early: rollbacks of 2 frames, 1 retry each
    const { result, calls } = await traced(1, { ...windowed, last: 20, costBound: 0.5, rollback: 2, retries: 1, window: 3 });
    expect(result.stats.retries).toBeGreaterThan(0);
    // the frame sampled right after each rollback (its number is not one more than the call's before) draws fresh offsets
    const landings = calls.filter((c, i) => i > 0 && c.frame !== calls[i - 1].frame + 1);
    expect(landings.length).toBe(result.stats.retries);
    for (const c of landings) {
      expect(zero(c.std)).toBe(false);
      // twice the samples on a retry
      expect(c.samples).toBe(2 * windowed.samples);
    }
  });

  it('refuses a window that is not a whole number of frames from 1 to MAX_WINDOW, and one beside a prior or another method', async () => {
    const pool = await SamplerPool.create(1, spawnNodeWorker, windowInit);
    try {
      for (const window of [0, 2.5, MAX_WINDOW + 1, Number.NaN]) {
        await expect(track(ref, pool, { ...windowed, window })).rejects.toThrow(/window: a whole number of frames from 1/);
      }
      await expect(track(ref, pool, { ...windowed, lineage: 0, window: 3 }, { distribution: gaussianAroundReference(DEFAULT_STD) })).rejects.toThrow(/window 3: applies to the tracker's own Gaussian sampling/);
    } finally {
      pool.close();
    }
  });
});
