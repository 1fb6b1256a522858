// .npz (AMASS) and JSON: read/write round trips, both frame-rate spellings,
// the .npy header (dtype, shape, Fortran order); processing steps and undo.
import { unzipSync, zipSync } from 'fflate';
import { describe, expect, it } from 'vitest';

import { fk, fkAll } from '../../web/src/motion/fk';
import { readMotion, writeMotion } from '../../web/src/motion/index';
import { readNpy, writeNpy } from '../../web/src/motion/npy';
import {
  alignGround, convertUpAxis, heading, normalizeFacing, referenceAt, resample, sampleAt, trim, undoLastStep, CANONICAL_HEADING,
} from '../../web/src/motion/process';
import { quatAngle, quatFromAxisAngleAt, quatSlerp } from '../../web/src/motion/rotation';
import { maxAbsDiff, maxRotationError, randomMotion, rng } from './motion-fixtures';

/** An AMASS-like .npz written the way NumPy does (one .npy per key). */
function amassNpz(frames: number, width: 156 | 72, rateKey: string, seed: number) {
  const r = rng(seed);
  const poses = Float64Array.from({ length: frames * width }, () => r() * 2 - 1);
  const trans = Float64Array.from({ length: frames * 3 }, () => r() * 3);
  const betas = Float64Array.from({ length: 16 }, () => r());
  const bytes = zipSync({
    'poses.npy': writeNpy([frames, width], poses),
    'trans.npy': writeNpy([frames, 3], trans),
    'betas.npy': writeNpy([16], betas),
    'gender.npy': writeNpy([], ['female']),
    [`${rateKey}.npy`]: writeNpy([], [120]),
  });
  return { bytes, poses, trans, betas };
}

describe('.npz (AMASS)', () => {
  for (const [width, rateKey] of [[156, 'mocap_framerate'], [72, 'mocap_frame_rate'], [156, 'mocap_frame_rate'], [72, 'mocap_framerate']] as const) {
    it(`reads a generated ${width === 156 ? 'SMPL-H' : 'SMPL'} file with '${rateKey}', and write → read round-trips`, () => {
      const src = amassNpz(25, width, rateKey, width + rateKey.length);
      const m = readMotion(src.bytes, 'gen.npz');
      expect(m).toMatchObject({ fps: 120, frames: 25 });
      expect(m.meta).toMatchObject({ format: 'npz', gender: 'female', units: 'm', upAxis: 'z' });
      for (let f = 0; f < 25; f++) {
        const body = width === 156 ? 66 : 72;
        expect(maxAbsDiff(m.poses.subarray(72 * f, 72 * f + body), src.poses.subarray(width * f, width * f + body))).toBe(0);
        if (width === 156) expect(Array.from(m.poses.subarray(72 * f + 66, 72 * f + 72))).toEqual([0, 0, 0, 0, 0, 0]);
      }
      expect(maxAbsDiff(m.trans, src.trans)).toBe(0);
      expect(maxAbsDiff(m.betas!, src.betas)).toBe(0);
      const back = readMotion(writeMotion(m, 'npz'), 'back.npz');
      expect(maxAbsDiff(back.poses, m.poses)).toBeLessThan(1e-12);
      expect(maxAbsDiff(back.trans, m.trans)).toBeLessThan(1e-12);
      expect(back.fps).toBe(120);
      expect(back.meta.gender).toBe('female');
    });
  }

  it('writes SMPL-H (156 columns) unless the SMPL hand joints carry rotations', () => {
    const m = randomMotion(5, 1);
    const cols = (bytes: Uint8Array) => readNpy(unzipSync(bytes)['poses.npy'], 'x.npz', 'poses').shape[1];
    expect(cols(writeMotion(m, 'npz'))).toBe(72);
    m.poses.fill(0, 0).forEach((_, i) => { if (i % 72 < 66) m.poses[i] = 0.1; });
    expect(cols(writeMotion(m, 'npz'))).toBe(156);
  });

  it('parses .npy headers: dtypes, big-endian, Fortran order, v2 headers', () => {
    const header = (h: string, major = 1) => {
      const text = h.padEnd(((Math.ceil((h.length + 13) / 64) * 64) - (major === 1 ? 11 : 13)), ' ') + '\n';
      const pre = major === 1 ? 10 : 12;
      const out = new Uint8Array(pre + text.length);
      out.set([0x93, 0x4e, 0x55, 0x4d, 0x50, 0x59, major, 0]);
      const dv = new DataView(out.buffer);
      if (major === 1) dv.setUint16(8, text.length, true); else dv.setUint32(8, text.length, true);
      for (let i = 0; i < text.length; i++) out[pre + i] = text.charCodeAt(i);
      return out;
    };
    const join = (a: Uint8Array, b: Uint8Array) => { const o = new Uint8Array(a.length + b.length); o.set(a); o.set(b, a.length); return o; };
    // (2, 3) float32 in Fortran order: memory holds columns.
    const f32 = new Float32Array([1, 4, 2, 5, 3, 6]);
    const fortran = readNpy(join(header("{'descr': '<f4', 'fortran_order': True, 'shape': (2, 3), }"), new Uint8Array(f32.buffer)), 'a.npz', 'x');
    expect(Array.from(fortran.data as Float64Array)).toEqual([1, 2, 3, 4, 5, 6]);
    const be = new Uint8Array(16);
    new DataView(be.buffer).setFloat64(0, 1.5, false);
    new DataView(be.buffer).setFloat64(8, -2, false);
    expect(Array.from(readNpy(join(header("{'descr': '>f8', 'fortran_order': False, 'shape': (2,), }", 2), be), 'a.npz', 'x').data as Float64Array)).toEqual([1.5, -2]);
    const i64 = new BigInt64Array([7n, -3n]);
    expect(Array.from(readNpy(join(header("{'descr': '<i8', 'fortran_order': False, 'shape': (2,), }"), new Uint8Array(i64.buffer)), 'a.npz', 'x').data as Float64Array)).toEqual([7, -3]);
    expect(readNpy(writeNpy([], ['neutral']), 'a.npz', 'gender').data).toEqual(['neutral']);
  });

  it('accepts the processed-AMASS layout root_orient + pose_body', () => {
    const r = rng(5);
    const root = Float64Array.from({ length: 12 }, r), body = Float64Array.from({ length: 4 * 63 }, r), trans = Float64Array.from({ length: 12 }, r);
    const m = readMotion(zipSync({
      'root_orient.npy': writeNpy([4, 3], root), 'pose_body.npy': writeNpy([4, 63], body),
      'trans.npy': writeNpy([4, 3], trans), 'mocap_frame_rate.npy': writeNpy([], [60]),
    }), 'proc.npz');
    expect(m.frames).toBe(4);
    expect(Array.from(m.poses.subarray(72, 75))).toEqual(Array.from(root.subarray(3, 6)));
    expect(Array.from(m.poses.subarray(75, 75 + 63))).toEqual(Array.from(body.subarray(63, 126)));
  });
});

describe('JSON (ours)', () => {
  it('write → read reproduces everything, meta included', () => {
    const m = alignGround(randomMotion(30, 11));
    m.betas = Float64Array.from([0.5, -1, 2]);
    const back = readMotion(writeMotion(m, 'json'), 'm.json');
    expect(maxAbsDiff(back.poses, m.poses)).toBe(0);
    expect(maxAbsDiff(back.trans, m.trans)).toBe(0);
    expect(Array.from(back.betas!)).toEqual([0.5, -1, 2]);
    expect(back.meta.steps).toEqual(m.meta.steps);
    expect(back.meta.format).toBe('json');
  });
});

describe('processing', () => {
  it('resamples to 30 Hz: source frames land exactly, in-between frames are slerp/lerp', () => {
    const m = randomMotion(121, 2, 0.8, 120);
    const r = resample(m);
    expect(r).toMatchObject({ fps: 30, frames: 31 });
    expect(maxAbsDiff(r.poses.subarray(72, 144), m.poses.subarray(4 * 72, 5 * 72))).toBeLessThan(1e-12);
    const src = randomMotion(11, 3, 0.8, 100);
    const r2 = resample(src, 30);
    // Frame 1 at 30 Hz = t 1/30 s = source frame 3.333…
    const a = 100 / 30 - 3;
    for (let j = 0; j < 24; j++) {
      const want = quatSlerp(quatFromAxisAngleAt(src.poses, 3 * 72 + 3 * j), quatFromAxisAngleAt(src.poses, 4 * 72 + 3 * j), a);
      expect(quatAngle(quatFromAxisAngleAt(r2.poses, 72 + 3 * j), want)).toBeLessThan(1e-7);
    }
    expect(r2.trans[3]).toBeCloseTo(src.trans[9] * (1 - a) + src.trans[12] * a, 12);
    expect(r2.meta.steps).toEqual([{ op: 'resample', fromFps: 100, toFps: 30, fromFrames: 11 }]);
  });

  it('240 Hz reference: the same rule; every 8th sample is a 30 Hz frame; the midpoint halves the rotation', () => {
    const m = randomMotion(10, 4, 1, 30);
    for (let k = 0; k < 9 * 8; k++) {
      const ref = referenceAt(m, k, 240);
      if (k % 8 === 0) expect(maxAbsDiff(ref.poses, m.poses.subarray((k / 8) * 72, (k / 8) * 72 + 72))).toBeLessThan(1e-12);
      if (k % 8 === 4) {
        const f = (k - 4) / 8;
        for (let j = 0; j < 24; j++) {
          const qa = quatFromAxisAngleAt(m.poses, f * 72 + 3 * j), qb = quatFromAxisAngleAt(m.poses, (f + 1) * 72 + 3 * j);
          const mid = quatFromAxisAngleAt(ref.poses, 3 * j);
          expect(Math.abs(quatAngle(qa, mid) - quatAngle(mid, qb))).toBeLessThan(1e-9);
        }
      }
    }
    const end = sampleAt(m, 99);
    expect(maxAbsDiff(end.trans, m.trans.subarray(27, 30))).toBe(0);
  });

  it('ground alignment puts the lowest foot point of the clip on z = 0; facing and up-axis; all undoable', () => {
    const m = randomMotion(20, 9, 0.3);
    const g = alignGround(m);
    const pos = fkAll(g);
    let lo = Infinity;
    for (let f = 0; f < 20; f++) for (const j of [7, 8, 10, 11]) lo = Math.min(lo, pos[f * 72 + 3 * j + 2]);
    expect(lo).toBeCloseTo(0, 12);
    const faced = normalizeFacing(g);
    expect(heading(faced, 0)).toBeCloseTo(CANONICAL_HEADING, 9);
    // Facing turns about the vertical: heights are unchanged.
    expect(maxAbsDiff(fkAll(faced).filter((_, i) => i % 3 === 2), pos.filter((_, i) => i % 3 === 2))).toBeLessThan(1e-9);
    const yUp = convertUpAxis(faced, 'y');
    // The motion as if written y-up: after conversion, old +y is the new +z.
    expect(fk(yUp, 0)[2]).toBeCloseTo(fk(faced, 0)[1], 9);
    const t = trim(yUp, 5, 15);
    expect(t.frames).toBe(10);
    let back = t;
    for (let i = 0; i < 4; i++) back = undoLastStep(back);
    expect(back.meta.steps).toEqual([]);
    // Trimming back pads with edge frames: compare the kept stretch.
    expect(maxAbsDiff(back.trans.subarray(15, 45), m.trans.subarray(15, 45))).toBeLessThan(1e-9);
    expect(maxRotationError(back.poses.subarray(5 * 72, 15 * 72), m.poses.subarray(5 * 72, 15 * 72))).toBeLessThan(1e-7);
    const rs = undoLastStep(resample(randomMotion(8, 1, 0.5, 30), 60));
    expect(rs.frames).toBe(8);
  });
});
