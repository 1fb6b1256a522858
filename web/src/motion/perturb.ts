// A synthetic model of a video pose estimator's errors, to test the tracker
// on shaky input (docs/metrics.md, "Perturbed inputs"). It is ours: no real
// estimator's error statistics were fitted; the figures below are chosen.
//
// Four parts, each scaled by the level (1: ×0.5, 2: ×1, 3: ×2):
//   - joint noise: every joint's local rotation (root orientation included)
//     times exp(n(t)), n white Gaussian per axis filtered over time by a
//     near-Gaussian kernel (σ 0.1 s): a pose error that drifts, as an
//     estimator's does, rather than flickering frame to frame;
//   - root jitter: white Gaussian noise on the root translation, per axis;
//   - a constant height offset: the whole clip floats or sinks (sign from the
//     seed), as an estimator's ground height is off;
//   - spikes: rare moments of one video frame (1/30 s) with a large error (a
//     failed detection): every joint turned by a fixed large angle about a
//     random axis and the root moved by a fixed distance in a random direction.
// Random numbers are counter-based (prior/state.ts: keyed by seed, stream,
// joint, frame) and the arithmetic is + − × ÷ √ and detmath.ts: the same
// (motion, level, seed) gives the same bits in every engine, and levels differ only by scale, so level 3 is level 2's noise
// doubled, with level 2's spikes among its own.
import { hashWords, normal } from '../prior/state';
import { dhypot } from './detmath';
import { MotionFormatError, requireFinite } from './errors';
import { smoothingKernel } from './smooth';
import { axisAngleFromQuat, quatConj, quatFromAxisAngleAt, quatFromAxisAngleParts, quatMul, type Quat } from './rotation';
import { POSE_WIDTH, SMPL_JOINTS, type ReferenceMotion } from './types';

export const PERTURB_LEVELS = [1, 2, 3] as const;
export type PerturbLevel = (typeof PERTURB_LEVELS)[number];

/** How much of the level-2 model each level applies. */
export const LEVEL_SCALE: Record<PerturbLevel, number> = { 1: 0.5, 2: 1, 3: 2 };

const DEG = Math.PI / 180;

/** The model at level 2 (the other levels scale every magnitude and the spike rate). */
export const NOISE_MODEL = {
  /** RMS angle of each joint's rotation error, degrees (outside spike frames) */
  jointRmsDeg: 5,
  /** σ of the (binomial, near-Gaussian) kernel the joint noise is filtered with, seconds (FWHM 2.35 σ) */
  correlationSeconds: 0.1,
  /** σ per axis of the root translation jitter, m (white, per frame) */
  rootJitter: 0.02,
  /** constant height offset of the whole clip, m (up or down by the seed) */
  heightOffset: 0.03,
  /** spikes per second of motion */
  spikesPerSecond: 0.25,
  /** how long a spike lasts, s (one frame of a 30 Hz video; more frames of a faster clip) */
  spikeSeconds: 1 / 30,
  /** a spike turns every joint by this many times jointRmsDeg and moves the root by this many times rootJitter */
  spikeFactor: 5,
} as const;

/** The seed the app's "test with noise" control perturbs the demo with (one seed, so a link's run is the same everywhere). */
export const APP_NOISE_SEED = 1;

export interface PerturbOptions {
  level: PerturbLevel;
  /** integer in [0, 2³²) */
  seed: number;
}

export interface Perturbation {
  motion: ReferenceMotion;
  /** frames a spike began at, ascending */
  spikes: number[];
  /** frames that got a spike, ascending */
  spikeFrames: number[];
  /** the height offset applied, m (signed) */
  heightOffset: number;
}

// stream words of the random numbers (any distinct constants)
const JOINT_STREAM = 0x6a6e7473;
const ROOT_STREAM = 0x726f6f74;
const SPIKE_STREAM = 0x73706b65;
const SIGN_STREAM = 0x7369676e;

/** Checks the options; the error names the option and what it takes. */
export function checkPerturbOptions(o: PerturbOptions): void {
  if (!(PERTURB_LEVELS as readonly unknown[]).includes(o?.level)) {
    throw new Error(`perturb: level: expected one of ${PERTURB_LEVELS.join(', ')}, got ${String(o?.level)}`);
  }
  if (!Number.isInteger(o.seed) || o.seed < 0 || o.seed > 0xffffffff) {
    throw new Error(`perturb: seed: expected an integer in [0, 4294967295], got ${String(o.seed)}`);
  }
}

function checkMotion(m: ReferenceMotion): void {
  const file = m?.meta?.source ?? '(motion)';
  if (!Number.isFinite(m.fps) || m.fps <= 0) throw new MotionFormatError(file, 'fps', 'a finite number > 0', `got ${m.fps}`);
  if (!Number.isInteger(m.frames) || m.frames < 1) throw new MotionFormatError(file, 'frames', 'an integer >= 1', `got ${m.frames}`);
  if (!(m.poses instanceof Float64Array) || m.poses.length !== m.frames * POSE_WIDTH) {
    throw new MotionFormatError(file, 'poses', `${m.frames} × ${POSE_WIDTH} numbers`, `got ${m.poses?.length}`);
  }
  if (!(m.trans instanceof Float64Array) || m.trans.length !== m.frames * 3) {
    throw new MotionFormatError(file, 'trans', `${m.frames} × 3 numbers`, `got ${m.trans?.length}`);
  }
  requireFinite(file, 'poses', m.poses);
  requireFinite(file, 'trans', m.trans);
}

/** Unit-variance low-pass noise: white deviates of `key` filtered by `kernel` (normalised to unit variance). */
function lowPassNoise(key: readonly number[], frames: number, kernel: Float64Array): Float64Array {
  let sq = 0;
  for (const x of kernel) sq += x * x;
  const width = kernel.length;
  const white = new Float64Array(frames + width - 1);
  for (let i = 0; i < white.length; i++) white[i] = normal(key, i);
  const out = new Float64Array(frames);
  const norm = 1 / Math.sqrt(sq);
  for (let t = 0; t < frames; t++) {
    let s = 0;
    for (let k = 0; k < width; k++) s += kernel[k] * white[t + k];
    out[t] = s * norm;
  }
  return out;
}

/** A random unit vector of `key` (deviates `dim`, `dim`+1, `dim`+2). */
function direction(key: readonly number[], dim: number): [number, number, number] {
  const v: [number, number, number] = [normal(key, dim), normal(key, dim + 1), normal(key, dim + 2)];
  const n = dhypot(v[0], v[1], v[2]);
  return n > 0 ? [v[0] / n, v[1] / n, v[2] / n] : [0, 0, 1];
}

/**
 * Spike of each frame: -1 for none, else the frame the spike began at (its
 * random numbers' key). A spike begins at a frame whose deviate falls under
 * the level's per-frame rate and lasts NOISE_MODEL.spikeSeconds.
 */
function spikesOf(seed: number, frames: number, fps: number, scale: number): Int32Array {
  const p = (NOISE_MODEL.spikesPerSecond * scale) / fps;
  const span = Math.max(1, Math.round(NOISE_MODEL.spikeSeconds * fps));
  const onset = new Int32Array(frames).fill(-1);
  for (let t = 0; t < frames; t++) {
    if (hashWords([seed, SPIKE_STREAM, t]) / 4294967296 >= p) continue;
    for (let k = t; k < Math.min(frames, t + span); k++) onset[k] = t;
  }
  return onset;
}

/** The motion with the level's estimator-like noise (a new motion; the input is not changed). */
export function perturbMotion(m: ReferenceMotion, o: PerturbOptions): Perturbation {
  checkPerturbOptions(o);
  checkMotion(m);
  const scale = LEVEL_SCALE[o.level];
  const seed = o.seed >>> 0;
  const T = m.frames;
  const axisSigma = (scale * NOISE_MODEL.jointRmsDeg * DEG) / Math.sqrt(3); // |n| has RMS √3 σ
  const kernel = smoothingKernel(NOISE_MODEL.correlationSeconds * m.fps);
  const spikeAngle = NOISE_MODEL.spikeFactor * scale * NOISE_MODEL.jointRmsDeg * DEG;
  const spikeJump = NOISE_MODEL.spikeFactor * scale * NOISE_MODEL.rootJitter;
  const spike = spikesOf(seed, T, m.fps, scale);

  const poses = new Float64Array(m.poses);
  const noise = new Float64Array(3);
  for (let j = 0; j < SMPL_JOINTS; j++) {
    const axes = [0, 1, 2].map((a) => lowPassNoise([seed, JOINT_STREAM, j, a], T, kernel));
    for (let t = 0; t < T; t++) {
      const o3 = t * POSE_WIDTH + 3 * j;
      for (let a = 0; a < 3; a++) noise[a] = axisSigma * axes[a][t];
      let q: Quat = quatMul(quatFromAxisAngleAt(poses, o3), quatFromAxisAngleAt(noise, 0));
      if (spike[t] >= 0) q = quatMul(q, quatFromAxisAngleParts(direction([seed, SPIKE_STREAM, spike[t], j], 0), spikeAngle));
      poses.set(axisAngleFromQuat(q), o3);
    }
  }

  const heightOffset = (hashWords([seed, SIGN_STREAM]) & 1 ? 1 : -1) * scale * NOISE_MODEL.heightOffset;
  const trans = new Float64Array(m.trans);
  const jitter = scale * NOISE_MODEL.rootJitter;
  for (let t = 0; t < T; t++) {
    for (let k = 0; k < 3; k++) trans[3 * t + k] += jitter * normal([seed, ROOT_STREAM], 3 * t + k);
    trans[3 * t + 2] += heightOffset;
    if (spike[t] >= 0) {
      const d = direction([seed, SPIKE_STREAM, spike[t], SMPL_JOINTS], 0);
      for (let k = 0; k < 3; k++) trans[3 * t + k] += spikeJump * d[k];
    }
  }
  const motion: ReferenceMotion = {
    ...m, poses, trans,
    ...(m.betas ? { betas: new Float64Array(m.betas) } : {}),
    meta: { ...m.meta, steps: [...m.meta.steps] },
  };
  const spikeFrames: number[] = [];
  spike.forEach((s, t) => { if (s >= 0) spikeFrames.push(t); });
  const spikes = [...new Set(spike.filter((s) => s >= 0))];
  return { motion, spikes, spikeFrames, heightOffset };
}

export interface PerturbationStats {
  /** RMS over joints and non-spike frames of the angle between clean and noisy local rotations, degrees */
  jointRmsDeg: number;
  /** the same over the spike frames; null without spikes */
  spikeJointRmsDeg: number | null;
  /** σ per axis of the root displacement over non-spike frames (its mean removed), m */
  rootJitter: [number, number, number];
  /** mean vertical root displacement over non-spike frames, m */
  heightOffset: number;
  /** autocorrelation of the joint rotation error at a lag of 0.1 s and 0.5 s (non-spike pairs) */
  correlation: { lag01: number; lag05: number };
  /** spike frames per second (a spike of a clip faster than 30 Hz spans several frames) */
  spikeFramesPerSecond: number;
}

/** Rotation error of each joint, local axis-angle log(q⁻¹ q'), frames × 72. */
function rotationErrors(clean: ReferenceMotion, noisy: ReferenceMotion): Float64Array {
  const e = new Float64Array(clean.frames * POSE_WIDTH);
  for (let o = 0; o < e.length; o += 3) {
    const d = quatMul(quatConj(quatFromAxisAngleAt(clean.poses, o)), quatFromAxisAngleAt(noisy.poses, o));
    e.set(axisAngleFromQuat(d), o);
  }
  return e;
}

/** Measures what a perturbation did: the figures docs/metrics.md states for each level. */
export function perturbationStats(clean: ReferenceMotion, noisy: ReferenceMotion, spikeFrames: readonly number[]): PerturbationStats {
  checkMotion(clean);
  checkMotion(noisy);
  if (clean.frames !== noisy.frames) throw new Error(`perturbation stats: ${noisy.frames} noisy frames against ${clean.frames} clean ones`);
  const T = clean.frames;
  const spike = new Uint8Array(T);
  for (const t of spikeFrames) spike[t] = 1;
  const e = rotationErrors(clean, noisy);
  let sq = 0, n = 0, sqSpike = 0, nSpike = 0;
  for (let t = 0; t < T; t++) {
    for (let o = t * POSE_WIDTH; o < (t + 1) * POSE_WIDTH; o += 3) {
      const a = Math.hypot(e[o], e[o + 1], e[o + 2]); // the geodesic angle, as axisAngleFromQuat takes the short way
      if (spike[t]) { sqSpike += a * a; nSpike++; } else { sq += a * a; n++; }
    }
  }
  const lag = (seconds: number): number => {
    const k = Math.round(seconds * clean.fps);
    let num = 0, den = 0;
    for (let t = 0; t < T; t++) {
      if (spike[t]) continue;
      for (let i = 0; i < POSE_WIDTH; i++) {
        const x = e[t * POSE_WIDTH + i];
        den += x * x;
        if (t + k < T && !spike[t + k]) num += x * e[(t + k) * POSE_WIDTH + i];
      }
    }
    return den > 0 ? num / den : 0;
  };
  const mean = [0, 0, 0], sqd = [0, 0, 0];
  let m = 0;
  for (let t = 0; t < T; t++) {
    if (spike[t]) continue;
    m++;
    for (let k = 0; k < 3; k++) mean[k] += noisy.trans[3 * t + k] - clean.trans[3 * t + k];
  }
  for (let k = 0; k < 3; k++) mean[k] /= Math.max(1, m);
  for (let t = 0; t < T; t++) {
    if (spike[t]) continue;
    for (let k = 0; k < 3; k++) sqd[k] += (noisy.trans[3 * t + k] - clean.trans[3 * t + k] - mean[k]) ** 2;
  }
  const sd = sqd.map((s) => Math.sqrt(s / Math.max(1, m - 1))) as [number, number, number];
  return {
    jointRmsDeg: n > 0 ? Math.sqrt(sq / n) / DEG : 0,
    spikeJointRmsDeg: nSpike > 0 ? Math.sqrt(sqSpike / nSpike) / DEG : null,
    rootJitter: sd,
    heightOffset: mean[2],
    correlation: { lag01: lag(0.1), lag05: lag(0.5) },
    spikeFramesPerSecond: (spikeFrames.length * clean.fps) / T,
  };
}
