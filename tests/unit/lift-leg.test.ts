// The lift-leg reference (web/src/motion/lift-leg.ts): a real standing frame
// of the demo with both feet down, 4 s at 30 Hz, the standing foot fixed,
// the lifted foot up at the keyframe height during the hold, smooth weights.
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';

import { repoRoot } from '../../web/src/engine/load-node';
import { demoMotion } from '../../web/src/motion/demo';
import { fk, fkAll } from '../../web/src/motion/fk';
import { keyframeWeights, LEG, LIFT_LEG, liftLegMotion } from '../../web/src/motion/lift-leg';
import type { ReferenceMotion } from '../../web/src/motion/types';

let demo: ReferenceMotion;
let lift: ReferenceMotion;
let J: Float64Array;
const at = (f: number, j: number): [number, number, number] => [J[72 * f + 3 * j], J[72 * f + 3 * j + 1], J[72 * f + 3 * j + 2]];
const dist = (a: readonly number[], b: readonly number[]): number => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

beforeAll(() => {
  demo = demoMotion(readFileSync(resolve(repoRoot, '.cache/motion/Boxing_Toes.bvh'), 'utf8'));
  lift = liftLegMotion(demo);
  J = fkAll(lift);
});

describe('lift-leg motion', () => {
  it('starts from a demo frame with both feet flat and still on the ground', () => {
    const D = fkAll(demo);
    const f = LIFT_LEG.demoFrame;
    for (const j of [LEG.left.foot, LEG.right.foot]) {
      expect(D[72 * f + 3 * j + 2]).toBeLessThan(0.04); // toe-base joints ~2 cm up when flat
      const v = Math.hypot(...[0, 1, 2].map((a) => (D[72 * (f + 1) + 3 * j + a] - D[72 * (f - 1) + 3 * j + a]) * 15));
      expect(v).toBeLessThan(0.1); // m/s
    }
    for (const j of [LEG.left.ankle, LEG.right.ankle]) expect(D[72 * f + 3 * j + 2]).toBeLessThan(0.11);
  });

  it('is 4 s at 30 Hz and begins and ends in the standing frame', () => {
    expect(lift.fps).toBe(30);
    expect(lift.frames).toBe(121);
    expect(lift.poses.length).toBe(72 * 121);
    expect(lift.trans.length).toBe(3 * 121);
    expect(lift.meta.source).toMatch(/lift leg \(Boxing_Toes.bvh frame 432/);
    const still = fk(demo, LIFT_LEG.demoFrame);
    for (const f of [0, 120]) for (let j = 0; j < 24; j++) expect(dist(at(f, j), [still[3 * j], still[3 * j + 1], still[3 * j + 2]])).toBeLessThan(1e-12);
  });

  it('keeps the standing foot where it is in every frame', () => {
    const s = LEG.right;
    for (const j of [s.ankle, s.foot]) {
      const p0 = at(0, j);
      for (let f = 1; f < lift.frames; f++) expect(dist(at(f, j), p0)).toBeLessThan(1e-9);
    }
  });

  it('raises the lifted foot to the keyframe height and holds it there', () => {
    const l = LEG.left.foot;
    // the keyframe pose: full shift and full lift
    const key = liftLegMotion(demo, { ...LIFT_LEG, keyframes: [{ t: 0, shift: 1, lift: 1 }, { t: 1 / 30, shift: 1, lift: 1 }] });
    const keyHeight = fk(key, 0)[3 * l + 2];
    expect(keyHeight - at(0, l)[2]).toBeGreaterThan(0.3);
    const hold = [1.9, 2.3].map((t) => Math.round(t * 30));
    for (let f = hold[0]; f <= hold[1]; f++) expect(Math.abs(at(f, l)[2] - keyHeight)).toBeLessThan(1e-9);
    const heights = Array.from({ length: lift.frames }, (_, f) => at(f, l)[2]);
    expect(Math.max(...heights)).toBeCloseTo(keyHeight, 9);
    // pelvis above the middle of the standing foot while the leg is up
    const mid = [0, 1].map((a) => (at(63, LEG.right.ankle)[a] + at(63, LEG.right.foot)[a]) / 2);
    expect(Math.hypot(at(63, 0)[0] - mid[0], at(63, 0)[1] - mid[1])).toBeLessThan(1e-6);
  });

  it('moves smoothly: no joint moves faster than 1.5 m/s, and accelerations stay small', () => {
    let maxStep = 0;
    let maxAcc = 0;
    for (let f = 1; f < lift.frames; f++) {
      for (let j = 0; j < 24; j++) {
        maxStep = Math.max(maxStep, dist(at(f, j), at(f - 1, j)));
        if (f + 1 < lift.frames) {
          const a = [0, 1, 2].map((k) => at(f + 1, j)[k] - 2 * at(f, j)[k] + at(f - 1, j)[k]);
          maxAcc = Math.max(maxAcc, Math.hypot(a[0], a[1], a[2]));
        }
      }
    }
    expect(maxStep).toBeGreaterThan(0.005);
    expect(maxStep).toBeLessThan(0.05); // 1.5 m/s
    expect(maxAcc).toBeLessThan(0.008); // m/frame², 7.2 m/s² at 30 Hz
  });

  it('eases between keyframes: the keyframe values at their times, monotone in between', () => {
    const keys = LIFT_LEG.keyframes;
    for (const k of keys) expect(keyframeWeights(keys, k.t)).toEqual({ shift: k.shift, lift: k.lift });
    expect(keyframeWeights(keys, -1)).toEqual({ shift: 0, lift: 0 });
    expect(keyframeWeights(keys, 10)).toEqual({ shift: 0, lift: 0 });
    let prev = 0;
    for (let t = 1.1; t <= 1.9; t += 0.01) {
      const w = keyframeWeights(keys, t).lift;
      expect(w).toBeGreaterThanOrEqual(prev - 1e-15);
      prev = w;
    }
    expect(keyframeWeights(keys, 1.5).lift).toBeCloseTo(0.5, 12); // smootherstep is symmetric
  });

  it('refuses a frame outside the demo and keyframes out of order', () => {
    expect(() => liftLegMotion(demo, { ...LIFT_LEG, demoFrame: 10_000 })).toThrow(/frame 10000 is not in the 450-frame motion/);
    expect(() => liftLegMotion(demo, { ...LIFT_LEG, keyframes: [{ t: 1, shift: 0, lift: 0 }, { t: 0.5, shift: 0, lift: 0 }] })).toThrow(/must increase/);
  });
});
