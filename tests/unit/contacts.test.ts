// Contact labels from a reference (tracking/contacts.ts) on hand-made
// motions with known answers, and on a reference the engine placed on its floor.
import { describe, expect, it } from 'vitest';

import { CONTACT_SPEED, MetricsError, SKATING_HEIGHT, type MetricMotion } from '../../web/src/metrics/index';
import type { ReferenceMotion } from '../../web/src/motion/types';
import { contactLabels, FOOT_POINTS, referenceContacts } from '../../web/src/tracking/contacts';
import { makeReference } from '../../web/src/tracking/reference';
import { characterFixture } from './sim-fixture';

const FPS = 30;
type Point = (t: number) => [number, number, number];

/** 24 joints at 1 m except the given ones; the left foot planted unless overridden, the right foot high. */
function motion(frames: number, points: Partial<Record<number, Point>>): MetricMotion {
  const base: Record<number, Point> = {
    [FOOT_POINTS.left[0]]: () => [0, 0, 0.08],     // ankle, flat foot
    [FOOT_POINTS.left[1]]: () => [0, 0.1, 0.02],   // toe base
    [FOOT_POINTS.right[0]]: () => [0.3, 0, 0.4],
    [FOOT_POINTS.right[1]]: () => [0.3, 0.1, 0.35],
  };
  const all = { ...base, ...points };
  const joints = new Float64Array(frames * 24 * 3);
  for (let t = 0; t < frames; t++) {
    for (let j = 0; j < 24; j++) joints.set(all[j] ? all[j]!(t) : [0, 0, 1], 3 * (24 * t + j));
  }
  return { fps: FPS, frames, joints };
}
const ones = (a: Uint8Array) => Array.from(a).filter((x) => x === 1).length;
/** Both points of the right foot moved by `at(t)` (ankle 6 cm above the toe base). */
const rightFoot = (at: Point): Partial<Record<number, Point>> => ({
  [FOOT_POINTS.right[0]]: (t) => { const p = at(t); return [p[0], p[1] - 0.1, p[2] + 0.06]; },
  [FOOT_POINTS.right[1]]: at,
});

describe('contactLabels on hand-made motions', () => {
  it('a planted foot is in contact in every frame; a foot swinging high in none', () => {
    const l = contactLabels(motion(30, rightFoot((t) => [0.3 + t / FPS, 0.1, 0.25 + 0.05 * Math.sin(t)])));
    expect(ones(l.left)).toBe(30);
    expect(ones(l.right)).toBe(0);
  });

  it('a foot swinging through a low point fast is not in contact, though low for a frame', () => {
    // 1.5 m/s forward, 2 cm up at frame 15, 5 cm higher per frame away from it
    const l = contactLabels(motion(30, rightFoot((t) => [1.5 * t / FPS, 0.1, 0.02 + 0.05 * Math.abs(t - 15)])));
    expect(ones(l.right)).toBe(0);
  });

  it('a foot sliding low is not in contact above the contact speed, and is below it', () => {
    const fast = contactLabels(motion(30, rightFoot((t) => [(2 * CONTACT_SPEED * t) / FPS, 0.1, 0.02])));
    expect(ones(fast.right)).toBe(0);
    const creep = contactLabels(motion(30, rightFoot((t) => [(0.5 * CONTACT_SPEED * t) / FPS, 0.1, 0.02])));
    expect(ones(creep.right)).toBe(30);
  });

  it('a planted foot lifted into the air for one frame: out of contact there and around it, in contact elsewhere', () => {
    const lift: Point = (t) => [0, 0.1, t === 15 ? 0.12 : 0.02];
    const l = contactLabels(motion(30, { [FOOT_POINTS.left[1]]: lift, [FOOT_POINTS.left[0]]: (t) => [0, 0, lift(t)[2] + 0.06] }));
    expect(l.left[15]).toBe(0);
    expect(l.left[14]).toBe(0);                      // it moves 10 cm within the central difference
    expect(l.left[16]).toBe(0);
    for (const t of [0, 5, 12, 18, 29]) expect(l.left[t]).toBe(1);
  });

  it('a foot low and still for one frame only (a tap at the bottom of a quick dip) is dropped as too short', () => {
    // heights mirror about frame 15, so its central-difference speed there is 0
    const tap = rightFoot((t) => [0.3, 0.1, 0.02 + 0.06 * Math.abs(t - 15)]);
    expect(ones(contactLabels(motion(30, tap)).right)).toBe(0);
    const raw = contactLabels(motion(30, tap), { minSeconds: 0 });
    expect(Array.from(raw.right.keys()).filter((t) => raw.right[t])).toEqual([15]);
  });

  it('the height threshold is the skating height on the joint, configurable', () => {
    const m = motion(30, rightFoot(() => [0.3, 0.1, SKATING_HEIGHT + 0.01]));
    expect(ones(contactLabels(m).right)).toBe(0);
    expect(ones(contactLabels(m, { height: SKATING_HEIGHT + 0.02 }).right)).toBe(30);
  });

  it('refuses bad input, naming the field', () => {
    expect(() => contactLabels(motion(1, {}))).toThrow(/motion.frames: contact labels needs at least 2 frames/);
    expect(() => contactLabels({ fps: 30, frames: 2, joints: new Float64Array(2 * 8 * 3) })).toThrow(/SMPL-24 foot joints, got 8/);
    const nan = motion(4, {});
    nan.joints[5] = Number.NaN;
    expect(() => contactLabels(nan)).toThrow(MetricsError);
    expect(() => contactLabels(motion(4, {}), { height: -1 })).toThrow(/options.height/);
    expect(() => contactLabels(motion(4, {}), { speed: 0 })).toThrow(/options.contactSpeed/);
    expect(() => contactLabels(motion(4, {}), { minSeconds: Number.NaN })).toThrow(/options.minSeconds/);
  });
});

describe('referenceContacts', () => {
  const fx = characterFixture();

  it('a character standing still, put on its floor by the floor rule, has both feet planted', () => {
    const frames = 20;
    const poses = new Float64Array(frames * 72);
    const trans = new Float64Array(frames * 3);
    for (let f = 0; f < frames; f++) {
      poses[f * 72] = Math.PI / 2;             // the T-pose upright, z-up
      trans[3 * f + 2] = 0.5;                  // floating: the floor rule puts it down
    }
    const m: ReferenceMotion = { fps: 30, frames, poses, trans, meta: { source: 'test', format: 'json', sourceFps: 30, sourceFrames: frames, units: 'm', upAxis: 'z', steps: [] } };
    const l = referenceContacts(makeReference(m, fx.character(), fx.sim()));
    expect(ones(l.left)).toBe(frames);
    expect(ones(l.right)).toBe(frames);
  });
});
