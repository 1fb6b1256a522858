// The evaluation's tracking methods (web/src/tracking/methods.ts): how CMA-ES
// spends a frame's budget, the --methods syntax, online CMA-ES in the
// tracker (deterministic over worker counts, rollouts counted exactly), the
// prior's defensive mixture (its share of the sample ids from the Gaussian),
// and the prior reported as unavailable when its model is missing.
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';

import { RECORD, TARGET_DOF, type Character } from '../../web/src/engine/core';
import { loadCoreNode, repoRoot } from '../../web/src/engine/load-node';
import { demoMotion } from '../../web/src/motion/demo';
import { CMAES, cmaesPlan, cmaesRunSeed, cmaesSampler, methodHooks, parseMethods } from '../../web/src/tracking/methods';
import { loadMethodNode } from '../../web/src/tracking/methods-node';
import { SamplerPool } from '../../web/src/tracking/pool';
import { spawnNodeWorker } from '../../web/src/tracking/pool-node';
import { controlStepTargets, initialState, makeReference, type TrackingReference } from '../../web/src/tracking/reference';
import { DEFAULT_WEIGHTS, partCuts, resultHash, track, type Distribution, type TrackProgress } from '../../web/src/tracking/tracker';

describe('cmaesPlan', () => {
  it('maps the documented budgets onto runs and generations', () => {
    expect(cmaesPlan(1000, 20)).toEqual({ runs: 20, generations: 8, rollouts: 980 });
    expect(cmaesPlan(250, 20)).toEqual({ runs: 19, generations: 2, rollouts: 247 });
    expect(cmaesPlan(100, 20)).toEqual({ runs: 7, generations: 2, rollouts: 91 });
    expect(cmaesPlan(2000, 20)).toEqual({ runs: 20, generations: 16, rollouts: 1940 });
  });

  it('never spends more than the budget, never more runs than saved states, never fewer generations than the minimum', () => {
    for (let n = 13; n <= 2500; n += 7) {
      for (const k of [1, 2, 5, 20, 33]) {
        const p = cmaesPlan(n, k);
        expect(p.rollouts).toBeLessThanOrEqual(n);
        expect(p.rollouts).toBe(p.runs * (CMAES.population * p.generations + 1));
        expect(p.runs).toBeGreaterThanOrEqual(1);
        expect(p.runs).toBeLessThanOrEqual(k);
        expect(p.generations).toBeGreaterThanOrEqual(CMAES.minGenerations);
        // what is left could not pay for one more generation of every run
        expect(n - p.rollouts).toBeLessThan(p.runs * CMAES.population + Math.floor(n / p.runs) + 1);
      }
    }
  });

  it('refuses a budget too small for one run', () => {
    expect(() => cmaesPlan(12, 20)).toThrow(/12 samples per frame cannot pay for one CMA-ES run of 2 generations of 6 \(13 rollouts\)/);
    expect(() => cmaesPlan(100, 0)).toThrow(/saved >= 1/);
  });

  it('gives each run of a frame its own seed', () => {
    const seeds = new Set(Array.from({ length: 40 }, (_, r) => cmaesRunSeed(7, r)));
    expect(seeds.size).toBe(40);
    expect(cmaesRunSeed(7, 3)).toBe(cmaesRunSeed(7, 3));
  });
});

describe('parseMethods', () => {
  it('gives every listed method the --samples budgets, or its own after =', () => {
    expect(parseMethods('gaussian,cmaes,prior', '1000,250')).toEqual([
      { name: 'gaussian', budgets: [1000, 250] }, { name: 'cmaes', budgets: [1000, 250] }, { name: 'prior', budgets: [1000, 250] },
    ]);
    expect(parseMethods('gaussian=1000, prior=1000/250/100', '60')).toEqual([
      { name: 'gaussian', budgets: [1000] }, { name: 'prior', budgets: [1000, 250, 100] },
    ]);
  });

  it('names what is wrong', () => {
    expect(() => parseMethods('gaussian,samcon', '100')).toThrow(/unknown method 'samcon' \(expected gaussian, cmaes, prior/);
    expect(() => parseMethods('cmaes,cmaes', '100')).toThrow(/cmaes is listed twice/);
    expect(() => parseMethods('prior=100/x', '100')).toThrow(/--methods prior=: expected positive integers separated by '\/', got '100\/x'/);
    expect(() => parseMethods('gaussian', '0')).toThrow(/--samples: expected positive integers/);
    expect(() => parseMethods('gaussian=1=2', '100')).toThrow(/unknown method/);
  });
});

describe('methods in Node', () => {
  it('reports the prior as unavailable when its model is missing, naming the file', async () => {
    const m = await loadMethodNode('prior', resolve(repoRoot, '.cache/no-such-dir/prior.onnx'));
    expect(m.available).toBe(false);
    if (!m.available) expect(m.reason).toBe('.cache/no-such-dir/prior.onnx not found (npm run train makes it)');
    expect(() => methodHooks('prior')).toThrow(/no prior model/);
    const g = await loadMethodNode('gaussian');
    expect(g.available && g.hooks.distribution).toBeTruthy();
    const c = await loadMethodNode('cmaes');
    expect(c.available && c.hooks.sampler).toBeTruthy();
  });
});

describe('online CMA-ES and the prior\'s defensive mixture in the tracker', () => {
  const init = { type: 'init', joints: null, options: {}, maxStarts: 4, maxKeep: 4, weights: DEFAULT_WEIGHTS } as const;
  // N = 40, K = 4: 3 runs of 2 generations (13 rollouts each) per frame
  const tiny = { samples: 40, saved: 4, seed: 5, first: 0, last: 4, retries: 0 };
  let ch: Character;
  let ref: TrackingReference;
  let S: number;
  beforeAll(async () => {
    const core = await loadCoreNode();
    ch = core.buildCharacter();
    const sim = ch.simulate();
    S = sim.dims.state;
    ref = makeReference(demoMotion(readFileSync(resolve(repoRoot, '.cache/motion/Boxing_Toes.bvh'), 'utf8')), ch, sim);
    sim.free();
  });
  afterAll(() => ch.free());

  async function run(workers: number, progress?: TrackProgress[]) {
    const pool = await SamplerPool.create(workers, spawnNodeWorker, init);
    try {
      return await track(ref, pool, tiny, { sampler: cmaesSampler(), onProgress: (p) => progress?.push(p) });
    } finally {
      pool.close();
    }
  }

  it('gives the same result bits on 1 and 2 workers and counts every rollout', async () => {
    const progress: TrackProgress[] = [];
    const one = await run(1, progress);
    const two = await run(2);
    expect(await resultHash(two)).toBe(await resultHash(one));
    const plan = cmaesPlan(tiny.samples, tiny.saved);
    expect(plan).toEqual({ runs: 3, generations: 2, rollouts: 39 });
    expect(one.frames).toBe(5);
    expect(one.stats.retries).toBe(0);
    expect(one.stats.samplesEvaluated).toBe(4 * plan.rollouts);
    // each frame keeps the runs' best end states, best first, each with a parent among the previous states
    for (const p of progress) {
      expect(p.costs.length).toBe(plan.runs);
      expect(p.elites.length).toBe(plan.runs * S);
      expect(p.bestCost).toBe(Math.min(...p.costs));
    }
    expect(one.cost.slice(1).every((c) => Number.isFinite(c) && c > 0)).toBe(true);
  });

  /** Frame 0 → 1 of the demo from two start states (the reference's frames 0 and 1), keeping `keep` records. */
  function frameFromTwoStates(keep: number) {
    const states = new Float64Array(2 * S);
    states.set(initialState(ref, 0, S), 0);
    states.set(initialState(ref, 1, S), S);
    return {
      seed: 3, frame: 1, qposPrev: ref.qpos.slice(0, ref.nq), qpos: ref.qpos.slice(ref.nq, 2 * ref.nq),
      qvel: ref.qvel.slice(ref.nv, 2 * ref.nv), stepQuats: controlStepTargets(ref, 0), planted: [0, 0] as const, starts: 2, states, keep,
    };
  }

  it('records each run as its own candidate whose parent is its start state', async () => {
    const pool = await SamplerPool.create(1, spawnNodeWorker, init);
    try {
      const base = frameFromTwoStates(4);
      // N = 60, K = 4: 4 runs of 2 generations, alternating over the 2 start states
      const out = await cmaesSampler()({ ref, pool, base, samples: 60, lineage: new Float64Array(2 * 51) });
      expect(out.records.map((r) => r[RECORD.sample])).toEqual([0, 1, 2, 3]);
      expect(out.records.map((r) => r[RECORD.start])).toEqual([0, 1, 0, 1]);
      expect(out.evaluated).toBe(4 * (6 * 2 + 1));
      expect(Array.from(out.costs)).toEqual(out.records.map((r) => r[RECORD.cost]));
      // runs 0 and 2 start from the same state with different seeds: different searches
      expect(out.records[0][RECORD.cost]).not.toBe(out.records[2][RECORD.cost]);
    } finally {
      pool.close();
    }
  });

  it('the prior\'s defensive mixture draws its share of the sample ids from the Gaussian, the rest from the prior, the same on 1 and 2 workers', async () => {
    // a stand-in prior that asks for +0.05 rad on every axis with no spread: its samples are recognisable
    const prior: Distribution = (_r, _f, _s, k) => ({ mean: new Float64Array(k * TARGET_DOF).fill(0.05), std: new Float64Array(k * TARGET_DOF) });
    const base = frameFromTwoStates(40);
    const sample = async (workers: number) => {
      const pool = await SamplerPool.create(workers, spawnNodeWorker, { ...init, maxStarts: 2, maxKeep: 40 });
      try {
        return await methodHooks('prior', prior, 0.25).sampler!({ ref, pool, base, samples: 40, lineage: new Float64Array(2 * TARGET_DOF) });
      } finally {
        pool.close();
      }
    };
    const one = await sample(1);
    expect(one.evaluated).toBe(40);
    expect(one.records.length).toBe(40);
    // sample ids 0..29 are the prior's (every offset 0.05 or clamped to its bound), 30..39 the Gaussian's
    for (const r of one.records) {
      const offsets = Array.from(r.subarray(RECORD.offset, RECORD.offset + TARGET_DOF));
      const fromPrior = offsets.filter((x) => x === 0.05).length > TARGET_DOF / 2;
      expect(fromPrior).toBe(r[RECORD.sample] < 30);
    }
    const two = await sample(2);
    const bySample = (o: typeof one) => [...o.records].sort((a, b) => a[RECORD.sample] - b[RECORD.sample]).map((r) => Array.from(r));
    expect(bySample(two)).toEqual(bySample(one));
    expect(Array.from(two.costs)).toEqual(Array.from(one.costs));
  });

  it('refuses a defensive share outside [0, 1) or beside another method, and splits the ids by partCuts', () => {
    const prior: Distribution = (_r, _f, _s, k) => ({ mean: new Float64Array(k * TARGET_DOF), std: new Float64Array(k * TARGET_DOF) });
    expect(() => methodHooks('prior', prior, 1)).toThrow(/defensive share: a number in \[0, 1\) expected, got 1/);
    expect(() => methodHooks('prior', prior, -0.1)).toThrow(/defensive share/);
    expect(() => methodHooks('gaussian', undefined, 0.25)).toThrow(/applies to the prior only/);
    expect(methodHooks('prior', prior, 0)).toEqual({ distribution: prior });
    expect(partCuts([0.75, 0.25], 40)).toEqual([0, 30, 40]);
    expect(partCuts([0.75, 0.25], 7)).toEqual([0, 5, 7]);
    expect(partCuts([1], 9)).toEqual([0, 9]);
    expect(() => partCuts([0.5, 0.4], 10)).toThrow(/sum to 1/);
    expect(() => partCuts([], 10)).toThrow(/sum to 1/);
  });
});
