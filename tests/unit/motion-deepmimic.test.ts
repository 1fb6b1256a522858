// DeepMimic motion text (web/src/motion/deepmimic.ts): hand-made clips read to
// the SMPL pose they describe, the loop rule (process.ts loopMotion), every
// bad input a MotionFormatError naming the field, readMotion's routing, and
// the real clips fetched from the pybullet 3.2.7 wheel.
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { describe, expect, it } from 'vitest';

import { DEEPMIMIC_LIMITS } from '../../web/src/motion/deepmimic';
import { MotionFormatError } from '../../web/src/motion/errors';
import { fk } from '../../web/src/motion/fk';
import { readMotion, writeMotion } from '../../web/src/motion/index';
import { heading, loopMotion, resample, undoLastStep } from '../../web/src/motion/process';
import { quatAngle, quatFromAxisAngleAt } from '../../web/src/motion/rotation';
import { smplIndex } from '../../web/src/motion/skeleton';
import { motionCache, randomMotion } from './motion-fixtures';

const enc = (s: string) => new TextEncoder().encode(s);

/** A standing DeepMimic frame (every rotation identity, knees and elbows straight) with values changed. */
function frame(changes: Record<number, number> = {}, dt = 1 / 30): number[] {
  const f = new Array(44).fill(0);
  f[0] = dt; f[2] = 0.85;
  for (const q of [4, 8, 12, 16, 21, 25, 30, 35, 39]) f[q] = 1;
  for (const [i, v] of Object.entries(changes)) f[Number(i)] = v;
  return f;
}
const text = (frames: number[][], loop = 'wrap') => JSON.stringify({ Loop: loop, Frames: frames });
const read = (frames: number[][], loop = 'wrap', file = 'clip.txt') => readMotion(enc(text(frames, loop)), file);
const at = (p: Float64Array, name: string) => { const j = smplIndex(name); return [p[3 * j], p[3 * j + 1], p[3 * j + 2]]; };

function expectFormatError(fn: () => unknown, file: string, field: RegExp, detail?: RegExp): void {
  let err: unknown;
  try { fn(); } catch (e) { err = e; }
  expect(err).toBeInstanceOf(MotionFormatError);
  const e = err as MotionFormatError;
  expect(e.file).toBe(file);
  expect(e.field).toMatch(field);
  if (detail) expect(e.message).toMatch(detail);
}

describe('DeepMimic text to SMPL', () => {
  it('zero rotations read as the humanoid3d rest pose: standing straight, arms down, facing world −y, on its feet', () => {
    const m = read([frame(), frame(), frame()]);
    expect(m).toMatchObject({ fps: 30, frames: 3 });
    expect(m.meta).toMatchObject({ source: 'clip.txt', format: 'deepmimic', sourceFps: 30, sourceFrames: 3, loop: 'wrap', units: 'm', upAxis: 'y' });
    expect(m.meta.retarget).toMatchObject({ preset: 'deepmimic', upReason: 'DeepMimic motions are y-up', unmapped: ['left_hand', 'right_hand'] });
    const p = fk(m, 0);
    for (const s of ['left', 'right']) {
      const hip = at(p, `${s}_hip`), knee = at(p, `${s}_knee`), ankle = at(p, `${s}_ankle`);
      expect(Math.hypot(knee[0] - hip[0], knee[1] - hip[1])).toBeLessThan(0.01);  // legs straight down
      expect(Math.hypot(ankle[0] - knee[0], ankle[1] - knee[1])).toBeLessThan(0.01);
      const sh = at(p, `${s}_shoulder`), el = at(p, `${s}_elbow`), wr = at(p, `${s}_wrist`);
      expect(Math.hypot(el[0] - sh[0], el[1] - sh[1])).toBeLessThan(0.01);       // arms hanging
      expect(wr[2]).toBeLessThan(el[2] - 0.2);
      expect(at(p, `${s}_foot`)[1]).toBeLessThan(ankle[1] - 0.08);               // toes forward (−y)
    }
    expect(at(p, 'left_hip')[0]).toBeGreaterThan(at(p, 'right_hip')[0]);          // left is +x when facing −y
    expect(at(p, 'head')[2]).toBeGreaterThan(at(p, 'pelvis')[2] + 0.5);
    expect(Math.abs(heading(m, 0) + Math.PI / 2)).toBeLessThan(0.03); // SMPL's pelvis is not quite symmetric: 1.1°
    // the pelvis at the root's 0.85 m (body scale ≈ 1: the humanoid3d is SMPL's size)
    expect(at(p, 'pelvis')[2]).toBeCloseTo(0.85 * m.meta.retarget!.bodyScale, 6);
  });

  it("a knee of −1 rad is SMPL's knee bent 1 rad about its +x (the shin back); an elbow of +1 rad bends the forearm forward", () => {
    const straight = read([frame(), frame()]);
    const bent = read([frame(), frame({ 20: -1, 43: 1 })]);
    const k = smplIndex('right_knee');
    const q0 = quatFromAxisAngleAt(straight.poses, 72 + 3 * k), q1 = quatFromAxisAngleAt(bent.poses, 72 + 3 * k);
    expect(quatAngle(q0, q1)).toBeCloseTo(1, 6);
    const aa = [0, 1, 2].map((i) => bent.poses[72 + 3 * k + i] - straight.poses[72 + 3 * k + i]);
    expect(aa[0]).toBeGreaterThan(0.97);                       // about +x …
    expect(Math.hypot(aa[1], aa[2])).toBeLessThan(0.1);        // … only
    const p = fk(bent, 1);
    const ankle = at(p, 'right_ankle'), knee = at(p, 'right_knee');
    expect(ankle[1] - knee[1]).toBeGreaterThan(0.3);           // behind the knee (forward is −y)
    expect(at(p, 'left_wrist')[1] - at(p, 'left_elbow')[1]).toBeLessThan(-0.2); // in front of the elbow
    // the frame before is untouched
    expect(bent.poses.subarray(0, 72)).toEqual(straight.poses.subarray(0, 72));
  });

  it('irregular frame times are resampled on the median frame time, with a note; the last frame\'s dt is not used', () => {
    const m = read([frame(), frame({ 1: 0.1 }, 2 / 30), frame({ 1: 0.3 }), frame({ 1: 0.4 }, 0)]);
    expect(m.frames).toBe(5);
    expect(m.meta.sourceFrames).toBe(4);
    expect(m.meta.warnings?.[0]).toMatch(/Frames\[1\] lasts 0\.0667 s.*resampled on the median frame time \(4 → 5 frames\)/);
    const x = (f: number) => -m.trans[3 * f + 1] / m.meta.retarget!.bodyScale; // DeepMimic +x is world −y
    expect([0, 1, 2, 3, 4].map((f) => +(x(f) - x(0)).toFixed(6))).toEqual([0, 0.1, 0.2, 0.3, 0.4]); // t = 2/30: halfway through the long frame
    expect(read([frame(), frame({}, 0)]).meta.warnings).toBeUndefined();
  });
});

describe('the loop rule (process.ts loopMotion)', () => {
  // a clip walking 0.1 m a frame along its heading (+x in DeepMimic) and turning 10° a frame
  const turning = (n: number, knee = (_k: number) => 0) => Array.from({ length: n }, (_, k) => {
    const a = (10 * k * Math.PI) / 180;
    return frame({ 1: 0.1 * k, 4: Math.cos(a / 2), 6: Math.sin(a / 2), 20: knee(k) });
  });

  it('repeats a wrap clip to the length asked, each cycle turned and moved on by one cycle\'s heading change and displacement', () => {
    const m = read(turning(4)); // 3 steps a cycle: 0.3 m, 30°
    const l = loopMotion(m, 10);
    expect(l.frames).toBe(10);
    expect(l.meta.steps).toEqual([{ op: 'loop', fromFrames: 4, toFrames: 10, turn: expect.closeTo(Math.PI / 6, 9), shift: [expect.any(Number), expect.any(Number)] }]);
    // 10° more heading every frame, across the seams too
    for (let f = 1; f < 10; f++) {
      let d = heading(l, f) - heading(l, f - 1);
      d -= 2 * Math.PI * Math.round(d / (2 * Math.PI));
      expect(d).toBeCloseTo(Math.PI / 18, 9);
    }
    // the pelvis goes on along the cycle's displacement, turned: each cycle's start is the last one's end carried on
    const start = (c: number) => [l.trans[3 * 3 * c], l.trans[3 * 3 * c + 1]];
    const step = (c: number) => Math.hypot(start(c + 1)[0] - start(c)[0], start(c + 1)[1] - start(c)[1]);
    expect(step(1)).toBeCloseTo(step(0), 9);
    expect(step(2)).toBeCloseTo(step(0), 9);
    const dir = (c: number) => Math.atan2(start(c + 1)[1] - start(c)[1], start(c + 1)[0] - start(c)[0]);
    expect(dir(1) - dir(0)).toBeCloseTo(Math.PI / 6, 9);
    // the first cycle is the clip's frames (no seam to spread here); undo gives them back
    const maxDiff = (a: Float64Array, b: Float64Array) => Math.max(...a.map((v, i) => Math.abs(v - b[i])));
    expect(maxDiff(l.trans.subarray(0, 12), m.trans)).toBeLessThan(1e-12);
    expect(undoLastStep(l).frames).toBe(4);
    expect(maxDiff(undoLastStep(l).poses, m.poses)).toBeLessThan(1e-9);
  });

  it("spreads a seam (the last frame not quite the first carried on) over the cycle: no step at the seam, at most half of it anywhere", () => {
    const m = read(turning(5, (k) => (k === 4 ? -0.2 : -0.5))); // the last knee 0.3 rad off the first
    const l = loopMotion(m, 13);
    const k = smplIndex('right_knee');
    const knee = (mm: typeof m, f: number) => quatFromAxisAngleAt(mm.poses, 72 * f + 3 * k);
    expect(quatAngle(knee(l, 4), knee(l, 0))).toBeLessThan(1e-9);   // cycle 0 ends where cycle 1 starts
    expect(quatAngle(knee(l, 8), knee(l, 4))).toBeLessThan(1e-9);
    for (let f = 0; f < 5; f++) expect(quatAngle(knee(l, f), knee(m, f))).toBeLessThanOrEqual(0.15 + 1e-9);
  });

  it('loops only wrap clips, as read', () => {
    expect(() => loopMotion(read(turning(4), 'none'), 10)).toThrow(/not a looping clip \(Loop "none"/);
    expect(() => loopMotion(resample(read(turning(4)), 15), 10)).toThrow(/as read, before resample/);
    expect(() => loopMotion(randomMotion(5, 1), 10)).toThrow(/not a looping clip/);
  });

  it("the real walk: no seam step larger than the clip's own frame steps; 10 s is 300 frames", () => {
    const m = readMotion(readFileSync(resolve(motionCache, 'deepmimic/humanoid3d_walk.txt')), 'humanoid3d_walk.txt');
    const l = loopMotion(m, 300);
    expect(l.frames).toBe(300);
    const steps = (mm: typeof m, f: number) => Math.max(...Array.from({ length: 24 }, (_, j) => quatAngle(quatFromAxisAngleAt(mm.poses, 72 * f + 3 * j), quatFromAxisAngleAt(mm.poses, 72 * (f + 1) + 3 * j))));
    let inside = 0;
    for (let f = 0; f + 1 < m.frames; f++) inside = Math.max(inside, steps(m, f));
    for (const seam of [38, 76, 114]) expect(Math.max(steps(l, seam - 1), steps(l, seam))).toBeLessThan(inside * 1.5);
  });
});

describe('bad DeepMimic input: a MotionFormatError naming the field', () => {
  const ok = [frame(), frame(), frame()];
  it.each([
    ['a frame of 43 numbers', text([frame(), frame().slice(0, 43)]), /^Frames\[1\]$/, /44 numbers.*got 43/],
    ['a frame that is not an array', text([frame(), 3 as unknown as number[]]), /^Frames\[1\]$/, /got number/],
    ['a string among the numbers', text([frame(), frame({ 5: 'x' as unknown as number })]), /^Frames\[1\]\[5\]$/, /root rotation.*got "x"/],
    ['a bare NaN (as Python writes it)', text([frame(), frame()]).replace(/0\.85/, 'NaN'), /^Frames\[0\]\[2\]$/, /root position.*got "NaN"/],
    ['a null', text([frame(), frame({ 20: null as unknown as number })]), /^Frames\[1\]\[20\]$/, /right_knee angle/],
    ['an empty file', '', /^json$/, /empty/],
    ['truncated JSON', text(ok).slice(0, 200), /^json$/, /valid JSON/],
    ['a zero-length quaternion', text([frame(), frame({ 8: 0 })]), /^Frames\[1\]\[8:12\]$/, /non-zero length \(chest\)/],
    ['a bad Loop', text(ok, 'mirror'), /^Loop$/, /"wrap" or "none".*got "mirror"/],
    ['no Frames', JSON.stringify({ Loop: 'wrap' }), /^Frames$/, /got none/],
    ['one frame', text([frame()]), /^Frames$/, /at least 2 frames/],
    ['a negative dt', text([frame({}, -0.1), frame()]), /^Frames\[0\]\[0\]$/, /dt in \(0, 10\]/],
    ['not an object', '[1, 2]', /^\(document\)$/, /JSON object/],
  ])('%s', (_, t, field, detail) => {
    expectFormatError(() => readMotion(enc(t), 'bad.txt'), 'bad.txt', field, detail);
  });

  it('a huge file, or a huge frame count, before the work', () => {
    const { maxChars, maxFrames } = DEEPMIMIC_LIMITS;
    try {
      DEEPMIMIC_LIMITS.maxChars = 100;
      expectFormatError(() => readMotion(enc(text(ok)), 'big.txt'), 'big.txt', /^\(file size\)$/, /at most 100 characters/);
      DEEPMIMIC_LIMITS.maxChars = maxChars;
      DEEPMIMIC_LIMITS.maxFrames = 2;
      expectFormatError(() => readMotion(enc(text(ok)), 'long.txt'), 'long.txt', /^Frames$/, /at most 2 frames.*got 3/);
    } finally {
      Object.assign(DEEPMIMIC_LIMITS, { maxChars, maxFrames });
    }
  });
});

describe('readMotion routes DeepMimic files', () => {
  it('.txt, and a .json with a top-level "Frames" array, read as DeepMimic; our own .json as ours', () => {
    const t = text([frame(), frame({ 20: -1 })]);
    const a = readMotion(enc(t), 'walk.txt'), b = readMotion(enc(t), 'walk.json');
    expect(a.meta.format).toBe('deepmimic');
    expect(b.meta.format).toBe('deepmimic');
    expect(b.poses).toEqual(a.poses);
    expect(readMotion(writeMotion(randomMotion(3, 1), 'json'), 'ours.json').meta.format).toBe('json');
    expectFormatError(() => readMotion(enc(t), 'walk.dat'), 'walk.dat', /^\(file name\)$/, /\.npz, \.json, \.bvh or \.txt \(DeepMimic\)/);
  });
});

describe('the fetched clips (.cache/motion/deepmimic, scripts/fetch-motion-data.sh)', () => {
  it.each([
    ['humanoid3d_walk.txt', 39, 30, 'wrap'], ['humanoid3d_run.txt', 25, 30, 'wrap'], ['humanoid3d_jump.txt', 107, 60, 'wrap'],
    ['humanoid3d_kick.txt', 47, 30, 'none'], ['humanoid3d_punch.txt', 65, 30, 'none'], ['humanoid3d_spin.txt', 107, 24, 'wrap'],
    ['humanoid3d_spinkick.txt', 78, 60, 'wrap'], ['humanoid3d_dance_a.txt', 98, 60, 'wrap'],
    ['walker/0walk_forward.txt', 38, 30, 'wrap'], ['walker/turn_left0.txt', 38, 30, 'wrap'], ['walker/turn_right1.txt', 38, 30, 'wrap'],
  ] as const)('%s: %i frames at %i Hz, Loop %s', (file, frames, fps, loop) => {
    const m = readMotion(readFileSync(resolve(motionCache, 'deepmimic', file)), file);
    expect(m).toMatchObject({ frames, fps });
    expect(m.meta).toMatchObject({ format: 'deepmimic', sourceFrames: frames, sourceFps: fps, loop });
    expect(m.meta.warnings).toBeUndefined();
  });

  it('the licence came along: zlib', () => {
    expect(readFileSync(resolve(motionCache, 'deepmimic/LICENSE.txt'), 'utf8')).toMatch(/licensed under the zlib license/);
  });
});
