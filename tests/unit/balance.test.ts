// Dynamic balance (the zero-moment-point test): the metric on hand-made
// per-frame distances, and the engine's distances (Sim.balance through
// balanceOutside) on motions of the character with known answers: standing
// still is balanced, swaying 10 cm at 3.75 Hz is not, free fall is a hop.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';

import { loadCoreNode } from '../../web/src/engine/load-node';
import type { Character, Core, Sim } from '../../web/src/engine/core';
import { balance, MetricsError, plausibilityReport } from '../../web/src/metrics/index';
import type { ReferenceMotion } from '../../web/src/motion/types';
import { balanceOutside } from '../../web/src/tracking/evaluate';
import { makeReference } from '../../web/src/tracking/reference';

describe('balance (metric)', () => {
  it('counts frames past the tolerance or without support, and skips hops', () => {
    const b = balance([0, 0.01, 0.06, Infinity, NaN, 0.049]);
    expect(b).toEqual({ frames: 5, unbalanced: 2, unsupported: 1, ratio: 0.4, meanOutsideMm: expect.any(Number) });
    expect(b.meanOutsideMm).toBeCloseTo((0 + 10 + 60 + 49) / 4, 9);
    expect(balance([0.06], 0.1).unbalanced).toBe(0);
    expect(balance([NaN, NaN])).toEqual({ frames: 0, unbalanced: 0, unsupported: 0, ratio: null, meanOutsideMm: null });
    expect(balance([Infinity]).meanOutsideMm).toBeNull();
  });

  it('refuses what is not a distance per frame', () => {
    expect(() => balance([0, -0.01])).toThrow(/frame 1: expected a distance >= 0, Infinity or NaN, got -0.01/);
    expect(() => balance([])).toThrow(MetricsError);
    expect(() => balance([0], 0)).toThrow(/options.balanceTolerance/);
    const still = { fps: 30, frames: 2, joints: new Float64Array(2 * 24 * 3) };
    expect(() => plausibilityReport(still, { balanceOutside: [0] })).toThrow(/options.balanceOutside: expected one value per frame \(2\)/);
    expect(plausibilityReport(still).balance).toBeNull();
    expect(plausibilityReport(still, { balanceOutside: [0, 0.2] }).balance?.unbalanced).toBe(1);
  });
});

describe('balanceOutside (engine)', () => {
  let core: Core;
  let ch: Character;
  let sim: Sim;
  beforeAll(async () => {
    core = await loadCoreNode();
    ch = core.buildCharacter();
    sim = ch.simulate();
  });
  afterAll(() => {
    sim.free();
    ch.free();
  });

  // the T-pose, upright (z-up), the pelvis moved by `move(f)`
  function motion(frames: number, move: (f: number) => [number, number, number]): ReferenceMotion {
    const poses = new Float64Array(frames * 72);
    const trans = new Float64Array(frames * 3);
    for (let f = 0; f < frames; f++) {
      poses[f * 72] = Math.PI / 2;
      trans.set(move(f), 3 * f);
    }
    return { fps: 30, frames, poses, trans, meta: { source: 'test', format: 'json', sourceFps: 30, sourceFrames: frames, units: 'm', upAxis: 'z', steps: [] } };
  }
  const distances = (m: ReferenceMotion) => {
    const ref = makeReference(m, ch, sim);
    return balanceOutside(sim, ref.qpos, ref.description);
  };

  it('finds standing still balanced in every frame', () => {
    expect(Array.from(distances(motion(12, () => [0, 0, 0])))).toEqual(new Array(12).fill(0));
  });

  it('finds a 10 cm sway at 3.75 Hz unbalanced where it accelerates most', () => {
    // x = 0.1 sin(2π f / 8): peak acceleration 0.1 (2π · 3.75)² ≈ 55 m/s², which
    // needs the centre of pressure metres away from the feet; at the zero
    // crossings (f = 4, 8) the acceleration is 0 and the pose is balanced
    const d = distances(motion(17, (f) => [0.1 * Math.sin((2 * Math.PI * f) / 8), 0, 0]));
    for (const f of [2, 6, 10, 14]) expect(d[f]).toBeGreaterThan(1);
    for (const f of [4, 8, 12]) expect(d[f]).toBe(0);
    expect(balance(d).ratio).toBeGreaterThan(0.5);
  });

  it('counts free fall as a hop, not as a frame without support', () => {
    const d = distances(motion(12, (f) => [0, 0, -0.5 * 9.81 * (f / 30) ** 2]));
    for (let f = 2; f < 10; f++) expect(d[f]).toBeNaN();
    // fewer than 3 frames: no acceleration at all
    expect(Array.from(distances(motion(2, () => [0, 0, 0])))).toEqual([NaN, NaN]);
  });

  it('refuses accelerations of the wrong size or not finite', () => {
    expect(() => sim.balance(new Float64Array(3), 0.03)).toThrow(/expected 57 accelerations, got 3/);
    const bad = new Float64Array(57);
    bad[10] = NaN;
    expect(() => sim.balance(bad, 0.03)).toThrow(/qacc 10 of 57 is not finite/);
    expect(() => sim.balance(new Float64Array(57), 0.03, new Float64Array(10))).toThrow(/window has 10 values, not a multiple of nq = 75/);
  });
});
