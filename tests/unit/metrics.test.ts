// Metrics on hand-made motions with known answers (web/src/metrics, docs/metrics.md).
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';

import skeleton from '../../wasm/data/smpl_neutral.json';
import {
  accelError,
  accelErrorPerFrame,
  applySimilarity,
  DEFAULT_SOLE_OFFSET,
  det3,
  floating,
  floorPenetration,
  footContacts,
  footSkating,
  globalMpjpe,
  jitter,
  jointAngleError,
  lowestPointHeights,
  MetricsError,
  mpjpe,
  paMpjpe,
  plausibilityReport,
  runOutcome,
  similarityAlign,
  SMPL_LEFT_FOOT,
  successRate,
  svd3,
  trackingReport,
  wilsonInterval,
  type MetricMotion,
} from '../../web/src/metrics';

const FPS = 30;
const J = 24;

/** SMPL neutral rest pose in the world frame (z-up): SMPL (x, y, z) → (x, −z, y), lowest joint at the sole offset. */
function standingPose(): Float64Array {
  const p = new Float64Array(3 * J);
  skeleton.joints.forEach(([x, y, z], j) => p.set([x, -z, y], 3 * j));
  let zmin = Infinity;
  for (let j = 0; j < J; j++) zmin = Math.min(zmin, p[3 * j + 2]);
  for (let j = 0; j < J; j++) p[3 * j + 2] += DEFAULT_SOLE_OFFSET - zmin;
  return p;
}
const STAND = standingPose();

/** A motion of `frames` frames; `edit(t, pose)` changes a copy of the standing pose for frame t. */
function motion(frames: number, edit: (t: number, pose: Float64Array) => void = () => {}, fps = FPS): MetricMotion {
  const joints = new Float64Array(frames * 3 * J);
  for (let t = 0; t < frames; t++) {
    const pose = STAND.slice();
    edit(t, pose);
    joints.set(pose, t * 3 * J);
  }
  return { fps, frames, joints };
}

function translate(pose: Float64Array, dx: number, dy: number, dz: number, joints?: number[]): void {
  for (const j of joints ?? [...Array(J).keys()]) {
    pose[3 * j] += dx;
    pose[3 * j + 1] += dy;
    pose[3 * j + 2] += dz;
  }
}

/** Row-major rotation from an axis (any length) and an angle. */
function rotation(axis: [number, number, number], angle: number): Float64Array {
  const n = Math.hypot(...axis);
  const [x, y, z] = axis.map((a) => a / n);
  const c = Math.cos(angle);
  const s = Math.sin(angle);
  const C = 1 - c;
  return new Float64Array([
    c + x * x * C, x * y * C - z * s, x * z * C + y * s,
    y * x * C + z * s, c + y * y * C, y * z * C - x * s,
    z * x * C - y * s, z * y * C + x * s, c + z * z * C,
  ]);
}

/** Applies s·R·x + t to every joint of every frame. */
function transformed(m: MetricMotion, scale: number, R: Float64Array, t: [number, number, number]): MetricMotion {
  const sim = { scale, rotation: R, translation: Float64Array.from(t) };
  return { ...m, joints: applySimilarity(sim, m.joints, m.joints.length / 3) };
}

function expectMetricsError(f: () => unknown, field: string, message?: RegExp): void {
  let err: unknown;
  try {
    f();
  } catch (e) {
    err = e;
  }
  expect(err).toBeInstanceOf(MetricsError);
  expect((err as MetricsError).field).toBe(field);
  if (message) expect((err as MetricsError).message).toMatch(message);
}

describe('floor penetration', () => {
  it('a motion 2 cm under the floor has 20 mm penetration', () => {
    const sunk = motion(10, (_, p) => translate(p, 0, 0, -0.02));
    const pen = floorPenetration(lowestPointHeights(sunk));
    expect(pen.meanMm).toBeCloseTo(20, 9);
    expect(pen.maxMm).toBeCloseTo(20, 9);
    expect(pen.frames).toBe(10);
  });

  it('the same from a simulator lowest-point array', () => {
    const pen = floorPenetration(lowestPointHeights(motion(4), { lowest: [-0.02, -0.02, -0.02, -0.02] }));
    expect(pen.meanMm).toBeCloseTo(20, 12);
  });

  it('averages over all frames and keeps the deepest', () => {
    const pen = floorPenetration([0, -0.02, 0.01, -0.04]);
    expect(pen.meanMm).toBeCloseTo(15, 12);
    expect(pen.maxMm).toBeCloseTo(40, 12);
    expect(pen.frames).toBe(2);
  });

  it('is zero for a pose standing on the floor, and the sole offset is applied', () => {
    expect(floorPenetration(lowestPointHeights(motion(3))).maxMm).toBe(0);
    // without the sole offset the lowest joint itself is the body's lowest point
    expect(lowestPointHeights(motion(1), { soleOffset: 0 })[0]).toBeCloseTo(DEFAULT_SOLE_OFFSET, 12);
    const deep = floorPenetration(lowestPointHeights(motion(2), { soleOffset: 0.05 }));
    expect(deep.meanMm).toBeCloseTo(30, 9);
  });
});

describe('floating', () => {
  it('a motion hovering 3 cm up floats 30 mm while its feet should be down', () => {
    const hover = motion(20, (_, p) => translate(p, 0, 0, 0.03));
    const contact = footContacts(hover);
    expect(Array.from(contact).every((c) => c === 1)).toBe(true);
    const f = floating(lowestPointHeights(hover), contact);
    expect(f.meanMm).toBeCloseTo(30, 9);
    expect(f.maxMm).toBeCloseTo(30, 9);
    expect(f.contactFrames).toBe(20);
  });

  it('is zero standing on the floor and ignores penetration', () => {
    expect(floating([0, 0, 0], [1, 1, 1]).meanMm).toBe(0);
    expect(floating([-0.02, -0.02], [1, 1]).maxMm).toBe(0);
  });

  it('counts only frames in contact, and is null with none', () => {
    expect(floating([0.1, 0.03, 0.5], [0, 1, 0]).meanMm).toBeCloseTo(30, 12);
    expect(floating([0.1, 0.2], [0, 0])).toEqual({ meanMm: null, maxMm: null, contactFrames: 0 });
  });

  it('a foot moving fast is not in contact; one slow foot is enough', () => {
    // whole body at 1 m/s: no foot point is slow
    const walk = motion(10, (t, p) => translate(p, t / FPS, 0, 0));
    expect(Array.from(footContacts(walk)).some((c) => c === 1)).toBe(false);
    // only the left toe moves: the other foot points still count as contact
    const drag = motion(10, (t, p) => translate(p, t / FPS, 0, 0, [SMPL_LEFT_FOOT]));
    expect(Array.from(footContacts(drag)).every((c) => c === 1)).toBe(true);
    expect(Array.from(footContacts(drag, { footJoints: [SMPL_LEFT_FOOT] })).some((c) => c === 1)).toBe(false);
  });
});

describe('foot skating', () => {
  it('a foot dragged at 1 m/s while in contact is sliding', () => {
    const drag = motion(31, (t, p) => translate(p, t / FPS, 0, 0, [SMPL_LEFT_FOOT]));
    expect(footSkating(drag)).toEqual({ ratio: 1, skatingSteps: 30, steps: 30 });
  });

  it('a static pose and a slow drag do not slide', () => {
    expect(footSkating(motion(10)).ratio).toBe(0);
    const slow = motion(10, (t, p) => translate(p, (0.4 * t) / FPS, 0, 0, [SMPL_LEFT_FOOT]));
    expect(footSkating(slow).ratio).toBe(0);
  });

  it('a foot moving fast above the contact height does not slide', () => {
    const swing = motion(10, (t, p) => translate(p, t / FPS, 0, 0.1));
    expect(footSkating(swing).ratio).toBe(0);
  });

  it('a foot lifting off (low in one frame of the step only) does not slide', () => {
    // the left toe rises 4 cm per frame from 2 cm while moving at 1 m/s: low only in frame 0
    const lift = motion(3, (t, p) => translate(p, t / FPS, 0, 0.04 * t, [SMPL_LEFT_FOOT]));
    expect(footSkating(lift, { footJoints: [SMPL_LEFT_FOOT] }).skatingSteps).toBe(0);
  });

  it('counts the share of steps, and only horizontal motion', () => {
    // drag during the first 5 of 10 steps, then stand still
    const part = motion(11, (t, p) => translate(p, Math.min(t, 5) / FPS, 0, 0, [SMPL_LEFT_FOOT]));
    expect(footSkating(part)).toEqual({ ratio: 0.5, skatingSteps: 5, steps: 10 });
    // a fast vertical move inside the contact band is not sliding
    const bob = motion(4, (t, p) => translate(p, 0, 0, t % 2 ? 0.025 : 0, [SMPL_LEFT_FOOT]));
    expect(footSkating(bob).ratio).toBe(0);
  });
});

describe('jitter', () => {
  it('a static pose has zero jitter', () => {
    expect(jitter(motion(10))).toBe(0);
  });

  it('constant velocity has zero jitter, a known quadratic has its acceleration', () => {
    expect(jitter(motion(10, (t, p) => translate(p, 0.01 * t, -0.02 * t, 0)))).toBeCloseTo(0, 9);
    // z = 0.001·t² m (t in frames): second difference 0.002 m = 2 mm/frame² at every joint
    expect(jitter(motion(10, (t, p) => translate(p, 0, 0, 0.001 * t * t)))).toBeCloseTo(2, 9);
  });
});

describe('accuracy', () => {
  const ref = motion(8, (t, p) => translate(p, 0.5 * Math.sin(t / 3), 0.1 * t, 0.02 * Math.cos(t)));

  it('MPJPE of a known offset', () => {
    const shifted = motion(8, (t, p) => {
      translate(p, 0.5 * Math.sin(t / 3), 0.1 * t, 0.02 * Math.cos(t));
      translate(p, 0.03, 0, -0.04); // 5 cm on every joint
    });
    expect(globalMpjpe(shifted, ref)).toBeCloseTo(50, 9);
    expect(mpjpe(shifted, ref)).toBeCloseTo(0, 9);
    expect(paMpjpe(shifted, ref)).toBeCloseTo(0, 6);
    // one joint off by 24 mm: 1 mm over 24 joints, globally and root-relative
    const oneJoint = motion(8, (t, p) => {
      translate(p, 0.5 * Math.sin(t / 3), 0.1 * t, 0.02 * Math.cos(t));
      translate(p, 0, 0.024, 0, [5]);
    });
    expect(globalMpjpe(oneJoint, ref)).toBeCloseTo(1, 9);
    expect(mpjpe(oneJoint, ref)).toBeCloseTo(1, 9);
    // the pelvis off by 24 mm: the other 23 joints are off by 24 mm root-relative
    const pelvis = motion(8, (t, p) => {
      translate(p, 0.5 * Math.sin(t / 3), 0.1 * t, 0.02 * Math.cos(t));
      translate(p, 0, 0, 0.024, [0]);
    });
    expect(globalMpjpe(pelvis, ref)).toBeCloseTo(1, 9);
    expect(mpjpe(pelvis, ref)).toBeCloseTo(23, 9);
    expect(mpjpe(pelvis, ref, { rootJoint: 3 })).toBeCloseTo(1, 9);
  });

  it('PA-MPJPE is 0 for a rotated, scaled and translated copy', () => {
    const copy = transformed(ref, 1.7, rotation([1, -2, 0.5], 2.1), [3, -1, 0.4]);
    expect(globalMpjpe(copy, ref)).toBeGreaterThan(100);
    expect(paMpjpe(copy, ref)).toBeCloseTo(0, 6);
  });

  it('PA-MPJPE can exceed MPJPE: the alignment is least squares, the metric a mean distance', () => {
    // one joint 1 m off: root-relative error sits on that joint alone, the L2 fit spreads it
    const ref1 = { fps: FPS, frames: 1, joints: new Float64Array([0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, -1, 0, 0]) };
    const out1 = { ...ref1, joints: ref1.joints.slice() };
    out1.joints[4] += 1;
    expect(mpjpe(out1, ref1)).toBeCloseTo(200, 9);
    expect(paMpjpe(out1, ref1)).toBeGreaterThan(mpjpe(out1, ref1));
  });

  it('PA-MPJPE does not undo a reflection', () => {
    const mirror = { ...ref, joints: ref.joints.map((v, i) => (i % 3 === 0 ? -v : v)) };
    expect(paMpjpe(mirror, ref)).toBeGreaterThan(10);
    const sim = similarityAlign(mirror.joints, ref.joints, J);
    expect(det3(sim.rotation)).toBeCloseTo(1, 12);
  });

  it('acceleration error of a known quadratic trajectory', () => {
    const still = motion(10);
    // every joint falls with a = 9 m/s²: second difference a/fps² = 0.01 m per frame²
    const falling = motion(10, (t, p) => translate(p, 0, 0, -0.5 * 9 * (t / FPS) ** 2));
    const perFrame = accelErrorPerFrame(falling, still);
    expect(perFrame.length).toBe(8);
    perFrame.forEach((e) => expect(e).toBeCloseTo(10, 9));
    expect(accelError(falling, still)).toBeCloseTo(10, 9);
    // a constant velocity offset adds no acceleration error
    const drifting = motion(10, (t, p) => translate(p, 0.02 * t, 0, 0));
    expect(accelError(drifting, still)).toBeCloseTo(0, 9);
  });
});

describe('Procrustes alignment', () => {
  const matrix = fc.array(fc.double({ min: -10, max: 10, noNaN: true }), { minLength: 9, maxLength: 9 });

  it('svd3 stays orthonormal for tiny entries whose products underflow', () => {
    // fast-check found this one: both non-zero entries in one row, 1e-218 and 1e-230
    const a = [0, 0, 0, 0, 0, 0, -1.04e-218, 0, -1.04e-230];
    const { u, s, v } = svd3(a);
    for (let r = 0; r < 3; r++) {
      for (let c = 0; c < 3; c++) {
        let uu = 0;
        let vv = 0;
        let usv = 0;
        for (let k = 0; k < 3; k++) {
          uu += u[3 * k + r] * u[3 * k + c];
          vv += v[3 * k + r] * v[3 * k + c];
          usv += u[3 * r + k] * s[k] * v[3 * c + k];
        }
        expect(uu).toBeCloseTo(r === c ? 1 : 0, 12);
        expect(vv).toBeCloseTo(r === c ? 1 : 0, 12);
        expect(Math.abs(usv - a[3 * r + c])).toBeLessThan(1e-240);
      }
    }
    expect(s[0] / 1e-218).toBeCloseTo(1.04, 12);
  });

  it('svd3 reconstructs, with orthonormal factors and ordered values', () => {
    fc.assert(
      fc.property(matrix, (a) => {
        const { u, s, v } = svd3(a);
        for (let r = 0; r < 3; r++) {
          for (let c = 0; c < 3; c++) {
            let usv = 0;
            let uu = 0;
            let vv = 0;
            for (let k = 0; k < 3; k++) {
              usv += u[3 * r + k] * s[k] * v[3 * c + k];
              uu += u[3 * k + r] * u[3 * k + c];
              vv += v[3 * k + r] * v[3 * k + c];
            }
            expect(usv).toBeCloseTo(a[3 * r + c], 9);
            expect(uu).toBeCloseTo(r === c ? 1 : 0, 9);
            expect(vv).toBeCloseTo(r === c ? 1 : 0, 9);
          }
        }
        expect(s[0]).toBeGreaterThanOrEqual(s[1]);
        expect(s[1]).toBeGreaterThanOrEqual(s[2]);
        expect(s[2]).toBeGreaterThanOrEqual(0);
      }),
    );
  });

  it('svd3 handles rank-deficient and zero matrices', () => {
    for (const a of [[0, 0, 0, 0, 0, 0, 0, 0, 0], [1, 2, 3, 2, 4, 6, -1, -2, -3], [1, 0, 0, 0, 1, 0, 0, 0, 0]]) {
      const { u, s, v } = svd3(a);
      expect(Math.abs(det3(u))).toBeCloseTo(1, 12);
      expect(Math.abs(det3(v))).toBeCloseTo(1, 12);
      for (let i = 0; i < 9; i++) {
        const r = Math.floor(i / 3);
        const c = i % 3;
        let usv = 0;
        for (let k = 0; k < 3; k++) usv += u[3 * r + k] * s[k] * v[3 * c + k];
        expect(usv).toBeCloseTo(a[i], 12);
      }
    }
  });

  it('aligns collinear points and maps coincident ones to the centroid', () => {
    const line = [0, 0, 0, 1, 1, 1, 2, 2, 2];
    const target = applySimilarity({ scale: 2, rotation: rotation([0, 0, 1], 1), translation: new Float64Array([1, 2, 3]) }, line, 3);
    const fit = applySimilarity(similarityAlign(line, target, 3), line, 3);
    fit.forEach((v, i) => expect(v).toBeCloseTo(target[i], 9));
    const point = similarityAlign([1, 1, 1, 1, 1, 1], [0, 0, 0, 2, 4, 6], 2);
    expect(point.scale).toBe(0);
    expect(Array.from(applySimilarity(point, [1, 1, 1], 1))).toEqual([1, 2, 3]);
  });

  const vec = fc.tuple(fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }));
  const similarity = fc.record({
    axis: vec.filter(([x, y, z]) => Math.hypot(x, y, z) > 0.1),
    angle: fc.double({ min: -Math.PI, max: Math.PI, noNaN: true }),
    scale: fc.double({ min: 0.2, max: 5, noNaN: true }),
    shift: vec,
  });
  const noisyPose = fc.array(fc.double({ min: -0.05, max: 0.05, noNaN: true }), { minLength: 3 * J, maxLength: 3 * J });
  const single = (joints: Float64Array): MetricMotion => ({ fps: FPS, frames: 1, joints });

  it('PA-MPJPE is invariant under a similarity of the output, equivariant under one of the reference', () => {
    fc.assert(
      fc.property(noisyPose, similarity, (noise, { axis, angle, scale, shift }) => {
        const ref = single(STAND);
        const out = single(STAND.map((v, i) => v + noise[i]));
        const base = paMpjpe(out, ref);
        const R = rotation(axis, angle);
        expect(paMpjpe(transformed(out, scale, R, shift), ref)).toBeCloseTo(base, 6);
        expect(paMpjpe(out, transformed(ref, scale, R, shift))).toBeCloseTo(scale * base, 6);
      }),
    );
  });

  it('the alignment is least-squares optimal: no perturbed similarity fits better', () => {
    fc.assert(
      fc.property(noisyPose, similarity, (noise, { axis, angle, scale, shift }) => {
        const target = STAND;
        const source = applySimilarity(
          { scale, rotation: rotation(axis, angle), translation: Float64Array.from(shift) },
          STAND.map((v, i) => v + noise[i]),
          J,
        );
        const sse = (pts: Float64Array) => pts.reduce((s, v, i) => s + (v - target[i]) ** 2, 0);
        const best = similarityAlign(source, target, J);
        const fitted = sse(applySimilarity(best, source, J));
        expect(fitted).toBeLessThanOrEqual(sse(source) + 1e-12);
        const nudged = {
          scale: best.scale * 1.01,
          rotation: rotation(axis, 0.01).map((_, k) => {
            const r = Math.floor(k / 3);
            const c = k % 3;
            const dR = rotation(axis, 0.01);
            return dR[3 * r] * best.rotation[c] + dR[3 * r + 1] * best.rotation[3 + c] + dR[3 * r + 2] * best.rotation[6 + c];
          }),
          translation: best.translation.map((v) => v + 0.001),
        };
        expect(fitted).toBeLessThanOrEqual(sse(applySimilarity(nudged, source, J)) + 1e-12);
      }),
    );
  });
});

describe('success', () => {
  const ref = motion(30, (t, p) => translate(p, t / FPS, 0, 0));

  it('a run that tracks every frame succeeds', () => {
    const near = motion(30, (t, p) => translate(p, t / FPS, 0.1, 0));
    expect(runOutcome(near, ref)).toMatchObject({ success: true, failedAt: null, reason: null });
    expect(runOutcome(near, ref).worstWindowMm).toBeCloseTo(0, 9);
  });

  it('a run that drifts beyond 0.5 m fails at the first such frame', () => {
    // drifts 0.05 m per frame sideways: 0.55 m at frame 11
    const drift = motion(30, (t, p) => translate(p, t / FPS, 0.05 * t, 0));
    expect(runOutcome(drift, ref)).toMatchObject({ success: false, failedAt: 11, reason: 'distance' });
    expect(runOutcome(drift, ref, { fallDistance: 1 })).toMatchObject({ success: false, failedAt: 21, reason: 'distance' });
  });

  it('a pelvis more than the fall drop below the reference is a fall, though the joints stay within 0.5 m', () => {
    const sunk = motion(30, (t, p) => translate(p, t / FPS, 0, t >= 10 ? -0.4 : 0));
    expect(runOutcome(sunk, ref)).toMatchObject({ success: false, failedAt: 10, reason: 'fall' });
    expect(runOutcome(sunk, ref, { fallDrop: 0.45 })).toMatchObject({ success: true });
  });

  describe('off track: upright, in another pose', () => {
    // collars, shoulders, elbows, wrists and hands 0.5 m up: 8 of the 22 body joints, 182 mm root-relative
    const ARMS = [13, 14, 16, 17, 18, 19, 20, 21, 22, 23];
    const long = motion(90, (t, p) => translate(p, t / FPS, 0, 0));
    const armsUpFrom = (from: number, to = Infinity) =>
      motion(90, (t, p) => {
        translate(p, t / FPS, 0, 0);
        if (t >= from && t < to) translate(p, 0, 0, 0.5, ARMS);
      });

    it('fails at the first 30-frame window averaging over 150 mm, where neither the pelvis nor the 0.5 m test sees it', () => {
      const r = runOutcome(armsUpFrom(40), long);
      // 25 frames of 8/22 × 0.5 m in a window of 30: 151.5 mm; the window of frames 35–64
      expect(r).toMatchObject({ success: false, failedAt: 35, reason: 'off-track' });
      expect(r.worstWindowMm).toBeCloseTo((1000 * 8 * 0.5) / 22, 6);
    });

    it('a short excursion in another pose averages out', () => {
      const r = runOutcome(armsUpFrom(40, 50), long);
      expect(r).toMatchObject({ success: true, reason: null });
      expect(r.worstWindowMm).toBeCloseTo((10 * (1000 * 8 * 0.5) / 22) / 30, 6);
    });

    it('a clip shorter than the window is one window', () => {
      const short = motion(10, () => {});
      expect(runOutcome(motion(10, (_, p) => translate(p, 0, 0, 0.5, ARMS)), short)).toMatchObject({ success: false, failedAt: 0, reason: 'off-track' });
    });
  });

  it('joint-angle error: one body joint turned 90° of the 17 the character moves is 90/17°; feet and hands do not count', () => {
    const frames = 4;
    const rest = new Float64Array(frames * 72);
    const bent = rest.slice();
    for (let t = 0; t < frames; t++) {
      bent[72 * t + 3 * 18] = Math.PI / 2; // left elbow about x
      bent[72 * t + 3 * 10 + 2] = 1; // left foot: not moved by the character
    }
    expect(jointAngleError(bent, rest, frames)).toBeCloseTo(90 / 17, 9);
    expect(jointAngleError(rest, rest, frames)).toBe(0);
    expect(() => jointAngleError(bent.subarray(0, 72), rest, frames)).toThrow(/output.poses/);
  });

  it('an output that stopped early or was flagged by the tracker fails', () => {
    const short = motion(20, (t, p) => translate(p, t / FPS, 0, 0));
    expect(runOutcome(short, ref)).toMatchObject({ success: false, failedAt: 20, reason: 'incomplete' });
    const flags = new Uint8Array(30);
    flags[7] = 1;
    expect(runOutcome(ref, ref, { failed: flags })).toMatchObject({ success: false, failedAt: 7, reason: 'tracker' });
  });

  it('success rate with Wilson 95 % intervals of known values', () => {
    const nine = successRate([...Array(9).fill(true), false]);
    expect(nine.rate).toBe(0.9);
    expect(nine.ci95.low).toBeCloseTo(0.5958, 4);
    expect(nine.ci95.high).toBeCloseTo(0.9821, 4);
    const half = wilsonInterval(5, 10);
    expect(half.low).toBeCloseTo(0.2366, 4);
    expect(half.high).toBeCloseTo(0.7634, 4);
    expect(wilsonInterval(0, 10).low).toBe(0);
    expect(wilsonInterval(0, 10).high).toBeCloseTo(0.2775, 4);
    expect(wilsonInterval(10, 10).low).toBeCloseTo(0.7225, 4);
    expect(wilsonInterval(10, 10).high).toBe(1);
    // 97 of 100 (Neural MoCon's Table 5 success rate, Huang et al., CVPR 2022, supplementary)
    const t5 = wilsonInterval(97, 100);
    expect(t5.low).toBeCloseTo(0.9155, 4);
    expect(t5.high).toBeCloseTo(0.9897, 4);
  });
});

describe('reports', () => {
  it('a motion report in mm and mm/frame²', () => {
    const sunk = motion(10, (t, p) => translate(p, 0, 0, -0.02 + 0.0005 * t * t));
    const r = plausibilityReport(sunk);
    expect(r.fps).toBe(FPS);
    expect(r.penetration.maxMm).toBeCloseTo(20, 9);
    expect(r.jitterMmPerFrame2).toBeCloseTo(1, 9);
    expect(r.footSkating?.ratio).toBe(0);
    const one = plausibilityReport(motion(1));
    expect(one.jitterMmPerFrame2).toBeNull();
    expect(one.footSkating).toBeNull();
    expect(one.floating.meanMm).toBeNull();
  });

  it('output vs reference: accuracy, run, plausibility with the reference contacts', () => {
    const ref = motion(12);
    // the output hovers 3 cm above a reference standing on the floor
    const out = motion(12, (_, p) => translate(p, 0, 0, 0.03));
    const r = trackingReport(out, ref);
    expect(r.framesCompared).toBe(12);
    expect(r.accuracy.globalMpjpeMm).toBeCloseTo(30, 9);
    expect(r.accuracy.mpjpeMm).toBeCloseTo(0, 9);
    expect(r.accuracy.paMpjpeMm).toBeCloseTo(0, 6);
    expect(r.accuracy.accelErrorMmPerFrame2).toBeCloseTo(0, 9);
    expect(r.run.success).toBe(true);
    expect(r.output.floating.meanMm).toBeCloseTo(30, 9);
    expect(r.reference.floating.meanMm).toBeCloseTo(0, 9);
    // the simulator's lowest point wins over the fallback
    const sim = trackingReport(out, ref, { outputLowest: new Float64Array(12).fill(-0.005) });
    expect(sim.output.penetration.meanMm).toBeCloseTo(5, 9);
    // a shorter output is compared on the reference's first frames and fails
    const short = trackingReport(motion(5), ref);
    expect(short.framesCompared).toBe(5);
    expect(short.run).toMatchObject({ success: false, failedAt: 5, reason: 'incomplete' });
  });
});

describe('bad input', () => {
  const good = motion(4);

  it('names the field of a malformed motion', () => {
    expectMetricsError(() => jitter({ ...good, fps: 0 }), 'motion.fps');
    expectMetricsError(() => jitter({ ...good, fps: NaN }), 'motion.fps');
    expectMetricsError(() => jitter({ ...good, frames: 2.5 }), 'motion.frames');
    expectMetricsError(() => jitter({ ...good, joints: new Float64Array(4 * 3 * J + 1) }), 'motion.joints', /not frames/);
    expectMetricsError(() => jitter({ ...good, joints: Array.from(good.joints) as unknown as Float64Array }), 'motion.joints');
    const nan = good.joints.slice();
    nan[3 * J + 3 * 5 + 2] = NaN;
    expectMetricsError(() => jitter({ ...good, joints: nan }), 'motion.joints', /frame 1, joint 5, axis z/);
    expectMetricsError(() => globalMpjpe({ ...good, joints: nan }, good), 'output.joints', /frame 1/);
    expectMetricsError(() => globalMpjpe(good, { ...good, joints: nan }), 'reference.joints', /frame 1/);
  });

  it('names mismatched pairs and too-short motions', () => {
    expectMetricsError(() => mpjpe(good, motion(5)), 'output.frames');
    const fewer = { fps: FPS, frames: 4, joints: new Float64Array(4 * 3 * 22) };
    expectMetricsError(() => paMpjpe(fewer, good), 'output.joints', /22 joints/);
    expectMetricsError(() => accelError(motion(2), motion(2)), 'output.frames', /at least 3/);
    expectMetricsError(() => jitter(motion(2)), 'motion.frames', /at least 3/);
    expectMetricsError(() => runOutcome(motion(5), good), 'output.frames');
    expectMetricsError(() => trackingReport({ ...good, fps: 25 }, good), 'output.fps');
  });

  it('names bad options', () => {
    expectMetricsError(() => lowestPointHeights(good, { lowest: [0, 0, 0] }), 'options.lowest', /length 3/);
    expectMetricsError(() => lowestPointHeights(good, { lowest: [0, NaN, 0, 0] }), 'options.lowest', /frame 1/);
    expectMetricsError(() => lowestPointHeights(good, { soleOffset: -1 }), 'options.soleOffset');
    expectMetricsError(() => footSkating(good, { footJoints: [7, 24] }), 'options.footJoints', /24/);
    expectMetricsError(() => footSkating(good, { speed: 0 }), 'options.speed');
    expectMetricsError(() => footContacts(good, { contactSpeed: Infinity }), 'options.contactSpeed');
    expectMetricsError(() => mpjpe(good, good, { rootJoint: -1 }), 'options.rootJoint');
    expectMetricsError(() => floating([0, 0], [1]), 'contact');
    expectMetricsError(() => floorPenetration([]), 'heights');
    expectMetricsError(() => runOutcome(good, good, { failed: [0] }), 'options.failed');
    expectMetricsError(() => runOutcome(good, good, { fallDistance: NaN }), 'options.fallDistance');
    expectMetricsError(() => runOutcome(good, good, { fallDrop: -1 }), 'options.fallDrop');
    expectMetricsError(() => trackingReport(good, good, { outputLowest: [0] }), 'options.outputLowest');
  });

  it('names bad success inputs', () => {
    expectMetricsError(() => successRate([]), 'outcomes');
    expectMetricsError(() => successRate([true, 1 as unknown as boolean]), 'outcomes[1]');
    expectMetricsError(() => wilsonInterval(11, 10), 'successes');
    expectMetricsError(() => wilsonInterval(0, 0), 'trials');
  });
});
