// The lift-leg reference (web/src/motion/lift-leg.ts): a real standing frame
// of the demo with both feet down, 4 s at 30 Hz; both feet planted while the
// weight shifts, the standing foot fixed throughout, the character's centre
// of mass above the standing foot whenever the other foot is off the floor,
// the lifted foot up at the keyframe height during the hold, smooth weights.
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';

import type { Character, Sim } from '../../web/src/engine/core';
import { loadCoreNode, repoRoot } from '../../web/src/engine/load-node';
import { demoMotion } from '../../web/src/motion/demo';
import { fk, fkAll, fkPose } from '../../web/src/motion/fk';
import { keyframeWeights, LEG, legIk, LIFT_LEG, liftLegMotion } from '../../web/src/motion/lift-leg';
import { quatAngle } from '../../web/src/motion/rotation';
import type { CentreOfMass, ReferenceMotion } from '../../web/src/motion/types';
import { centreOfMassOf } from '../../web/src/tracking/reference';

let demo: ReferenceMotion;
let lift: ReferenceMotion;
let J: Float64Array;
let character: Character;
let sim: Sim;
let com: CentreOfMass;
const at = (f: number, j: number): [number, number, number] => [J[72 * f + 3 * j], J[72 * f + 3 * j + 1], J[72 * f + 3 * j + 2]];
const dist = (a: readonly number[], b: readonly number[]): number => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
const comAt = (m: ReferenceMotion, f: number) => com(m.poses.slice(72 * f, 72 * f + 72), [m.trans[3 * f], m.trans[3 * f + 1], m.trans[3 * f + 2]]);
const STAND = LEG.left;
const LIFTED = LEG.right;

beforeAll(async () => {
  const core = await loadCoreNode();
  character = core.buildCharacter();
  sim = character.simulate();
  com = centreOfMassOf(character, sim);
  demo = demoMotion(readFileSync(resolve(repoRoot, '.cache/motion/Boxing_Toes.bvh'), 'utf8'));
  lift = liftLegMotion(demo, com);
  J = fkAll(lift);
});

afterAll(() => {
  sim?.free();
  character?.free();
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
    expect(lift.meta.source).toMatch(/lift leg \(Boxing_Toes.bvh frame 447/);
    const still = fk(demo, LIFT_LEG.demoFrame);
    for (const f of [0, 120]) for (let j = 0; j < 24; j++) expect(dist(at(f, j), [still[3 * j], still[3 * j + 1], still[3 * j + 2]])).toBeLessThan(1e-12);
  });

  it('keeps the standing foot where it is in every frame, and the other foot until the leg lifts', () => {
    for (const j of [STAND.ankle, STAND.foot]) {
      const p0 = at(0, j);
      for (let f = 1; f < lift.frames; f++) expect(dist(at(f, j), p0)).toBeLessThan(1e-9);
    }
    for (let f = 1; f < lift.frames; f++) {
      if (keyframeWeights(LIFT_LEG.keyframes, f / 30).lift > 0) continue;
      for (const j of [LIFTED.ankle, LIFTED.foot]) expect(dist(at(f, j), at(0, j))).toBeLessThan(1e-9);
    }
  });

  it('moves the centre of mass over the standing foot before the other foot leaves the floor', () => {
    const mid = (f: number) => [0, 1].map((a) => (at(f, STAND.ankle)[a] + at(f, STAND.foot)[a]) / 2);
    const offset = (f: number) => { const c = comAt(lift, f); const m = mid(f); return Math.hypot(c[0] - m[0], c[1] - m[1]); };
    expect(offset(0)).toBeGreaterThan(0.08); // the standing frame has its weight between the feet
    for (let f = 0; f < lift.frames; f++) {
      const w = keyframeWeights(LIFT_LEG.keyframes, f / 30);
      if (w.lift > 0) expect(offset(f)).toBeLessThan(1e-4);
    }
    // the pelvis stays about as high as it was (a knee bend, not a squat)
    expect(Math.min(...Array.from({ length: lift.frames }, (_, f) => at(f, 0)[2]))).toBeGreaterThan(at(0, 0)[2] - 0.05);
  });

  it('solves a leg onto its foot (two-bone IK)', () => {
    const f = LIFT_LEG.demoFrame;
    const pose = Float64Array.from(demo.poses.subarray(72 * f, 72 * f + 72));
    const trans = [demo.trans[3 * f], demo.trans[3 * f + 1], demo.trans[3 * f + 2]] as [number, number, number];
    const before = fkPose(pose, 0, trans, 0);
    const ankle: [number, number, number] = [before.positions[3 * STAND.ankle], before.positions[3 * STAND.ankle + 1], before.positions[3 * STAND.ankle + 2]];
    const foot = before.rotations[STAND.ankle];
    const moved: [number, number, number] = [trans[0] + 0.08, trans[1] - 0.05, trans[2] - 0.03];
    legIk(pose, moved, STAND, ankle, foot);
    const after = fkPose(pose, 0, moved, 0);
    expect(dist([after.positions[3 * STAND.ankle], after.positions[3 * STAND.ankle + 1], after.positions[3 * STAND.ankle + 2]], ankle)).toBeLessThan(1e-9);
    expect(quatAngle(after.rotations[STAND.ankle], foot)).toBeLessThan(1e-9);
    // out of reach: the leg points at the target, straight
    legIk(pose, [moved[0], moved[1], moved[2] + 0.5], STAND, ankle, foot);
    const far = fkPose(pose, 0, [moved[0], moved[1], moved[2] + 0.5], 0).positions;
    const p = (j: number) => [far[3 * j], far[3 * j + 1], far[3 * j + 2]];
    expect(dist(p(STAND.hip), p(STAND.ankle))).toBeCloseTo(dist(p(STAND.hip), p(STAND.knee)) + dist(p(STAND.knee), p(STAND.ankle)), 6);
  });

  it('raises the lifted foot to the keyframe height and holds it there', () => {
    const l = LIFTED.foot;
    // the keyframe pose: full shift and full lift
    const key = liftLegMotion(demo, com, { ...LIFT_LEG, keyframes: [{ t: 0, shift: 1, lift: 1 }, { t: 1 / 30, shift: 1, lift: 1 }] });
    const keyHeight = fk(key, 0)[3 * l + 2];
    expect(keyHeight - at(0, l)[2]).toBeGreaterThan(0.2);
    const hold = [1.9, 2.3].map((t) => Math.round(t * 30));
    for (let f = hold[0]; f <= hold[1]; f++) expect(Math.abs(at(f, l)[2] - keyHeight)).toBeLessThan(1e-4);
    const heights = Array.from({ length: lift.frames }, (_, f) => at(f, l)[2]);
    expect(Math.max(...heights)).toBeCloseTo(keyHeight, 4);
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

  it('refuses a frame outside the demo, keyframes out of order and a centre of mass that is not finite', () => {
    expect(() => liftLegMotion(demo, com, { ...LIFT_LEG, demoFrame: 10_000 })).toThrow(/frame 10000 is not in the 450-frame motion/);
    expect(() => liftLegMotion(demo, com, { ...LIFT_LEG, keyframes: [{ t: 1, shift: 0, lift: 0 }, { t: 0.5, shift: 0, lift: 0 }] })).toThrow(/must increase/);
    const broken: CentreOfMass = () => [NaN, NaN, NaN];
    expect(() => liftLegMotion(demo, broken)).toThrow(/centre of mass is not finite at frame 7/); // frames 0–6 are the standing frame
  });
});
