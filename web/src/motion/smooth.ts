// Cleaning a shaky motion before it is tracked: a video estimator's output
// jitters from frame to frame and has rare one-frame failures (spikes); a
// tracker that follows them spends its samples on noise and falls. Two passes,
// both zero-phase (no lag), on the root translation and on every joint's
// local rotation as a quaternion (signs made continuous first):
//   1. a running median over a short window, which removes spikes shorter
//      than half the window and leaves steps and slopes where they are;
//   2. a near-Gaussian low-pass (the binomial kernel), which takes the white
//      jitter down by about √(2√π σ) for σ in frames.
// The arithmetic is + − × ÷ √ and detmath.ts, so every engine gives the same bits.
import { dhypot } from './detmath';
import { MotionFormatError } from './errors';
import { POSE_WIDTH, SMPL_JOINTS, type ReferenceMotion } from './types';
import { axisAngleFromQuat, quatFromAxisAngleAt } from './rotation';
import { fkAll } from './fk';
import { DEFAULT_FPS, resample } from './process';

export interface SmoothOptions {
  /** σ of the low-pass kernel, seconds (0: none) */
  sigmaSeconds: number;
  /** half-width of the median window, seconds (0: none); the window is 2 round(h fps) + 1 frames */
  medianSeconds: number;
}

/** The cleaning `mocon track --smooth on` applies (chosen on the suite's training windows: docs/metrics.md, "Cleaning"). */
export const SMOOTH_DEFAULT: Readonly<SmoothOptions> = { sigmaSeconds: 0.05, medianSeconds: 0.05 };

/** Whether a motion is cleaned before tracking: 'auto' when its joints jitter more than SHAKY_JITTER. */
export const SMOOTH_MODES = ['auto', 'on', 'off'] as const;
export type SmoothMode = (typeof SMOOTH_MODES)[number];
export const isSmoothMode = (v: string): v is SmoothMode => (SMOOTH_MODES as readonly string[]).includes(v);
/**
 * --smooth's default: a shaky motion is cleaned, a clean one tracked as read
 * (on the suite's noisy windows the falls came twice as late, and no clean
 * window is touched: docs/experiments/2026-12-20-input-cleaning.md).
 */
export const DEFAULT_SMOOTH: SmoothMode = 'auto';

/**
 * Joint jitter (mm/frame² at 30 Hz, jitterOfPoses) above which 'auto' cleans a motion.
 * Clean captures measured here: 3–9; `mocon perturb` level 1: 30–45 (docs/metrics.md, "Cleaning").
 */
export const SHAKY_JITTER = 20;

/**
 * Smoothing weights of variance ≈ σ² (frames): the binomial kernel
 * C(2n, n + k), n = round(2σ²), which is close to a Gaussian of σ² = n / 2
 * and, unlike exp(), is made of × and ÷ only, so every engine computes the
 * same bits (detmath.ts). Cut where it falls under 1e-3 of its centre (beyond ±3.7 σ).
 */
export function smoothingKernel(sigma: number): Float64Array {
  const n = Math.round(2 * sigma * sigma);
  const half: number[] = [1];
  for (let k = 1; k <= n; k++) {
    const w = (half[k - 1] * (n - k + 1)) / (n + k);
    if (w < 1e-3) break;
    half.push(w);
  }
  const r = half.length - 1;
  const w = new Float64Array(2 * r + 1);
  for (let k = 0; k <= r; k++) w[r + k] = w[r - k] = half[k];
  return w;
}

/**
 * Channel c of `x` (frames × width) at frame s, continued past the clip's ends
 * by odd reflection (2 x₀ − x₋ₛ): a slope stays a slope there, so neither
 * pass pulls the first and last frames towards the middle of the clip.
 */
function at(x: Float64Array, width: number, frames: number, s: number, c: number): number {
  if (s >= 0 && s < frames) return x[s * width + c];
  const edge = s < 0 ? 0 : frames - 1;
  const mirror = Math.min(frames - 1, Math.max(0, 2 * edge - s));
  return 2 * x[edge * width + c] - x[mirror * width + c];
}

/** Each channel of `x` (frames × width) filtered by `kernel` (its weights sum to 1 after normalising). */
function lowPass(x: Float64Array, width: number, kernel: Float64Array): Float64Array {
  const frames = x.length / width;
  const r = (kernel.length - 1) >> 1;
  let wsum = 0;
  for (const w of kernel) wsum += w;
  const out = new Float64Array(x.length);
  for (let t = 0; t < frames; t++) {
    for (let c = 0; c < width; c++) {
      let v = 0;
      for (let k = -r; k <= r; k++) v += kernel[k + r] * at(x, width, frames, t + k, c);
      out[t * width + c] = v / wsum;
    }
  }
  return out;
}

/** Each channel's running median over 2h + 1 frames. */
function runningMedian(x: Float64Array, width: number, h: number): Float64Array {
  const frames = x.length / width;
  const out = new Float64Array(x.length);
  const win = new Float64Array(2 * h + 1);
  for (let t = 0; t < frames; t++) {
    for (let c = 0; c < width; c++) {
      for (let k = -h; k <= h; k++) win[k + h] = at(x, width, frames, t + k, c);
      out[t * width + c] = win.sort()[h];
    }
  }
  return out;
}

/** Both passes of `o` on a frames × width signal. */
function filterChannels(x: Float64Array, width: number, fps: number, o: SmoothOptions): Float64Array {
  const h = Math.round(o.medianSeconds * fps);
  const m = h > 0 ? runningMedian(x, width, h) : x;
  return o.sigmaSeconds > 0 ? lowPass(m, width, smoothingKernel(o.sigmaSeconds * fps)) : m;
}

function checkSmoothOptions(o: SmoothOptions): void {
  for (const k of ['sigmaSeconds', 'medianSeconds'] as const) {
    if (!(o[k] >= 0 && o[k] <= 1)) throw new MotionFormatError('smooth', k, 'seconds in [0, 1]', `got ${o[k]}`);
  }
}

/** The motion cleaned by `o` (a new motion; the input is not changed); `jitterBefore`: jointJitter(m), when the caller has it. */
export function smoothMotion(m: ReferenceMotion, o: SmoothOptions = SMOOTH_DEFAULT, jitterBefore = jointJitter(m)): ReferenceMotion {
  checkSmoothOptions(o);
  const T = m.frames;
  const trans = filterChannels(m.trans, 3, m.fps, o);
  const poses = new Float64Array(m.poses.length);
  const q = new Float64Array(4 * T);
  for (let j = 0; j < SMPL_JOINTS; j++) {
    for (let t = 0; t < T; t++) {
      const p = quatFromAxisAngleAt(m.poses, t * POSE_WIDTH + 3 * j);
      // q and −q are one rotation: keep each frame on the side of the last so the channels are continuous
      const flip = t > 0 && p[0] * q[4 * t - 4] + p[1] * q[4 * t - 3] + p[2] * q[4 * t - 2] + p[3] * q[4 * t - 1] < 0 ? -1 : 1;
      for (let k = 0; k < 4; k++) q[4 * t + k] = flip * p[k];
    }
    const f = filterChannels(q, 4, m.fps, o);
    for (let t = 0; t < T; t++) {
      const n = dhypot(f[4 * t], f[4 * t + 1], f[4 * t + 2], f[4 * t + 3]);
      const aa = axisAngleFromQuat([f[4 * t] / n, f[4 * t + 1] / n, f[4 * t + 2] / n, f[4 * t + 3] / n]);
      poses.set(aa, t * POSE_WIDTH + 3 * j);
    }
  }
  const out = { ...m, poses, trans, ...(m.betas ? { betas: new Float64Array(m.betas) } : {}) };
  return { ...out, meta: { ...m.meta, steps: [...m.meta.steps], smoothed: { ...o, jitterBefore, jitterAfter: jointJitter(out) } } };
}

/**
 * The joints' jitter, mm/frame² at 30 Hz (the motion resampled to 30 Hz when
 * it is at another rate, so that the figure and SHAKY_JITTER mean the same for
 * every file): the metrics' jitter (docs/metrics.md) of the SMPL joints, in
 * detmath's arithmetic so that the 'auto' choice is the same in every engine.
 */
export function jointJitter(motion: ReferenceMotion): number {
  const m = motion.fps === DEFAULT_FPS ? motion : resample(motion, DEFAULT_FPS);
  if (m.frames < 3) return 0;
  const x = fkAll(m);
  const n = 3 * SMPL_JOINTS;
  let s = 0;
  for (let t = 1; t + 1 < m.frames; t++) {
    for (let i = t * n; i < (t + 1) * n; i += 3) {
      s += dhypot(x[i - n] - 2 * x[i] + x[i + n], x[i - n + 1] - 2 * x[i + 1] + x[i + n + 1], x[i - n + 2] - 2 * x[i + 2] + x[i + n + 2]);
    }
  }
  return (1000 * s) / ((m.frames - 2) * SMPL_JOINTS);
}

/** The joints' jitter of `m` when `mode` cleans it ('auto': when it is over SHAKY_JITTER), else null. */
function jitterToClean(m: ReferenceMotion, mode: SmoothMode): number | null {
  if (mode === 'off') return null;
  const jitter = jointJitter(m);
  return mode === 'on' || jitter > SHAKY_JITTER ? jitter : null;
}

/** Whether `mode` cleans `m`. */
export const shouldSmooth = (m: ReferenceMotion, mode: SmoothMode): boolean => jitterToClean(m, mode) !== null;

/** The motion as `mode` gives it to the tracker: cleaned with SMOOTH_DEFAULT when it cleans it, else itself. */
export function smoothIf(m: ReferenceMotion, mode: SmoothMode): ReferenceMotion {
  const jitter = jitterToClean(m, mode);
  return jitter === null ? m : smoothMotion(m, SMOOTH_DEFAULT, jitter);
}

/** The note a reader prints for a cleaned motion; null when it was not cleaned. */
export function smoothNote(m: ReferenceMotion): string | null {
  const s = m.meta.smoothed;
  if (!s) return null;
  return `cleaned before tracking: median over ±${(1000 * s.medianSeconds).toFixed(0)} ms, low-pass σ ${(1000 * s.sigmaSeconds).toFixed(0)} ms; ` +
    `joint jitter ${s.jitterBefore.toFixed(1)} -> ${s.jitterAfter.toFixed(1)} mm/frame² (--smooth off keeps the input as it is)`;
}
