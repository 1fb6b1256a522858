// The input cleaning (motion/smooth.ts): it takes the synthetic estimator
// noise's jitter and spikes out, leaves a slow motion nearly as it was, gives
// the same bits every time, and refuses bad options without touching the motion.
import { describe, expect, it } from 'vitest';

import { globalMpjpe } from '../../web/src/metrics/index';
import { fkAll } from '../../web/src/motion/fk';
import { perturbMotion } from '../../web/src/motion/perturb';
import { jointJitter, SHAKY_JITTER, shouldSmooth, smoothingKernel, smoothMotion, SMOOTH_DEFAULT } from '../../web/src/motion/smooth';
import type { ReferenceMotion } from '../../web/src/motion/types';
import { maxRotationError } from './motion-fixtures';

/** A smooth made motion: every pose channel a sum of two slow sines (0.1–0.6 Hz), the root walking at 1 m/s. */
function slowMotion(frames: number, fps = 30): ReferenceMotion {
  const poses = new Float64Array(frames * 72);
  const trans = new Float64Array(frames * 3);
  for (let f = 0; f < frames; f++) {
    const t = f / fps;
    for (let i = 0; i < 72; i++) {
      const f1 = 0.1 + 0.5 * ((i * 7) % 11) / 10, f2 = 0.1 + 0.3 * ((i * 5) % 13) / 12;
      poses[f * 72 + i] = 0.3 * Math.sin(2 * Math.PI * f1 * t + i) + 0.15 * Math.sin(2 * Math.PI * f2 * t + 2 * i);
    }
    poses[f * 72] += Math.PI / 2;
    trans.set([t, 0.1 * Math.sin(2 * Math.PI * 0.3 * t), 0.9 + 0.02 * Math.sin(2 * Math.PI * 0.5 * t)], f * 3);
  }
  return { fps, frames, poses, trans, meta: { source: 'slow', format: 'json', sourceFps: fps, sourceFrames: frames, units: 'm', upAxis: 'z', steps: [] } };
}

/** Global MPJPE (mm) of the SMPL joints of two motions of the same length (the metrics' definition). */
const mpjpe = (a: ReferenceMotion, b: ReferenceMotion): number =>
  globalMpjpe({ fps: a.fps, frames: a.frames, joints: fkAll(a) }, { fps: b.fps, frames: b.frames, joints: fkAll(b) });

const clean = slowMotion(600);

describe('smoothMotion', () => {
  it('leaves a slow motion within 5 mm and 0.03 rad of where it was', () => {
    const s = smoothMotion(clean);
    expect(mpjpe(s, clean)).toBeLessThan(5);
    expect(maxRotationError(s.poses, clean.poses)).toBeLessThan(0.03);
  });

  it('takes most of the synthetic noise out: jitter under a third, error to the clean motion lower at every level', () => {
    for (const level of [1, 2, 3] as const) {
      const noisy = perturbMotion(clean, { level, seed: 9 }).motion;
      const s = smoothMotion(noisy);
      expect(jointJitter(s)).toBeLessThan(jointJitter(noisy) / 3);
      expect(mpjpe(s, clean)).toBeLessThan(mpjpe(noisy, clean));
    }
  });

  it('removes a one-frame spike: the frame ends up near its neighbours, not near the spike', () => {
    const spiked = { ...clean, poses: new Float64Array(clean.poses), trans: new Float64Array(clean.trans) };
    const t = 300, j = 18; // left elbow
    spiked.poses[72 * t + 3 * j] += 1.2;
    spiked.trans[3 * t + 2] += 0.3;
    const s = smoothMotion(spiked);
    expect(Math.abs(s.poses[72 * t + 3 * j] - clean.poses[72 * t + 3 * j])).toBeLessThan(0.05);
    expect(Math.abs(s.trans[3 * t + 2] - clean.trans[3 * t + 2])).toBeLessThan(0.01);
  });

  it('gives the same bits every time and does not change its input', () => {
    const noisy = perturbMotion(clean, { level: 2, seed: 3 }).motion;
    const before = new Float64Array(noisy.poses);
    const a = smoothMotion(noisy), b = smoothMotion(noisy);
    expect(Buffer.from(a.poses.buffer).equals(Buffer.from(b.poses.buffer))).toBe(true);
    expect(Buffer.from(a.trans.buffer).equals(Buffer.from(b.trans.buffer))).toBe(true);
    expect(Buffer.from(noisy.poses.buffer).equals(Buffer.from(before.buffer))).toBe(true);
  });

  it('with both passes off returns the motion unchanged', () => {
    const s = smoothMotion(clean, { sigmaSeconds: 0, medianSeconds: 0 });
    expect(maxRotationError(s.poses, clean.poses)).toBeLessThan(1e-9);
    expect(Array.from(s.trans)).toEqual(Array.from(clean.trans));
  });

  it('refuses options outside [0, 1] s, naming the option', () => {
    expect(() => smoothMotion(clean, { ...SMOOTH_DEFAULT, sigmaSeconds: -0.1 })).toThrow(/sigmaSeconds: expected seconds in \[0, 1\]/);
    expect(() => smoothMotion(clean, { ...SMOOTH_DEFAULT, medianSeconds: Number.NaN })).toThrow(/medianSeconds/);
    expect(() => smoothMotion(clean, { ...SMOOTH_DEFAULT, sigmaSeconds: 5 })).toThrow(/got 5/);
  });
});

describe('the auto rule', () => {
  it('cleans the perturbed motion and leaves the clean one', () => {
    expect(jointJitter(clean)).toBeLessThan(SHAKY_JITTER / 4);
    expect(shouldSmooth(clean, 'auto')).toBe(false);
    expect(shouldSmooth(perturbMotion(clean, { level: 1, seed: 1 }).motion, 'auto')).toBe(true);
    expect(shouldSmooth(clean, 'on')).toBe(true);
    expect(shouldSmooth(perturbMotion(clean, { level: 3, seed: 1 }).motion, 'off')).toBe(false);
  });
});

describe('smoothingKernel', () => {
  it('is symmetric, peaks at its centre and has variance close to σ²', () => {
    for (const sigma of [1, 1.5, 3]) {
      const w = smoothingKernel(sigma);
      const r = (w.length - 1) / 2;
      let sum = 0, m2 = 0;
      for (let k = -r; k <= r; k++) {
        expect(w[r + k]).toBe(w[r - k]);
        sum += w[r + k];
        m2 += k * k * w[r + k];
      }
      expect(w[r]).toBe(1);
      expect(Math.sqrt(m2 / sum)).toBeGreaterThan(0.85 * sigma);
      expect(Math.sqrt(m2 / sum)).toBeLessThan(1.15 * sigma);
    }
  });
});
