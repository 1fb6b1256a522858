// The motion the metrics read, and the checks every metric runs on its input.
// Pure: no DOM, no Node APIs (runs in the browser, in Workers and in Node).

/**
 * Joint positions of a motion, as the metrics see it.
 * World frame z-up, metres, floor is the plane z = 0.
 */
export interface MetricMotion {
  /** frames per second, > 0 */
  fps: number;
  /** number of frames, integer >= 1 */
  frames: number;
  /** frames × J × 3 positions (x, y, z per joint, joints of a frame contiguous) */
  joints: Float64Array;
}

/** Bad input to a metric: `field` names what was wrong (e.g. "reference.joints"). */
export class MetricsError extends Error {
  constructor(
    readonly field: string,
    message: string,
  ) {
    super(`${field}: ${message}`);
    this.name = 'MetricsError';
  }
}

/** SMPL-24 joint indices the metrics use by default. */
export const SMPL_PELVIS = 0;
export const SMPL_LEFT_ANKLE = 7;
export const SMPL_RIGHT_ANKLE = 8;
export const SMPL_LEFT_FOOT = 10;
export const SMPL_RIGHT_FOOT = 11;
export const SMPL_FOOT_JOINTS: readonly number[] = [
  SMPL_LEFT_ANKLE,
  SMPL_RIGHT_ANKLE,
  SMPL_LEFT_FOOT,
  SMPL_RIGHT_FOOT,
];

/**
 * Checks a motion and returns its joint count J. Throws MetricsError naming
 * `name.fps`, `name.frames` or `name.joints` (with the first non-finite entry).
 */
export function checkMotion(m: MetricMotion, name: string): number {
  if (m === null || typeof m !== 'object') throw new MetricsError(name, 'expected a motion object');
  if (typeof m.fps !== 'number' || !Number.isFinite(m.fps) || m.fps <= 0) {
    throw new MetricsError(`${name}.fps`, `expected a finite number > 0, got ${String(m.fps)}`);
  }
  if (!Number.isInteger(m.frames) || m.frames < 1) {
    throw new MetricsError(`${name}.frames`, `expected an integer >= 1, got ${String(m.frames)}`);
  }
  if (!(m.joints instanceof Float64Array)) {
    throw new MetricsError(`${name}.joints`, 'expected a Float64Array of frames × J × 3');
  }
  const perFrame = m.joints.length / m.frames;
  if (!Number.isInteger(perFrame) || perFrame === 0 || perFrame % 3 !== 0) {
    throw new MetricsError(
      `${name}.joints`,
      `length ${m.joints.length} is not frames (${m.frames}) × J × 3 for any J >= 1`,
    );
  }
  const J = perFrame / 3;
  const bad = firstNonFinite(m.joints);
  if (bad >= 0) {
    const f = Math.floor(bad / perFrame);
    const j = Math.floor((bad % perFrame) / 3);
    throw new MetricsError(
      `${name}.joints`,
      `non-finite value ${m.joints[bad]} at frame ${f}, joint ${j}, axis ${'xyz'[bad % 3]}`,
    );
  }
  return J;
}

/** Checks that output and reference have the same joint count and frame count; returns J. */
export function checkPair(output: MetricMotion, reference: MetricMotion): number {
  const J = checkMotion(output, 'output');
  const Jr = checkMotion(reference, 'reference');
  if (J !== Jr) {
    throw new MetricsError('output.joints', `has ${J} joints per frame, reference has ${Jr}`);
  }
  if (output.frames !== reference.frames) {
    throw new MetricsError('output.frames', `is ${output.frames}, reference has ${reference.frames}`);
  }
  return J;
}

/** Throws unless the motion has at least `n` frames (finite differences need them). */
export function requireFrames(m: MetricMotion, name: string, n: number, what: string): void {
  if (m.frames < n) {
    throw new MetricsError(`${name}.frames`, `${what} needs at least ${n} frames, got ${m.frames}`);
  }
}

/** Checks a list of joint indices against J. */
export function checkJointIndices(indices: readonly number[], J: number, field: string): void {
  if (!Array.isArray(indices) || indices.length === 0) {
    throw new MetricsError(field, 'expected a non-empty array of joint indices');
  }
  for (const i of indices) {
    if (!Number.isInteger(i) || i < 0 || i >= J) {
      throw new MetricsError(field, `joint index ${String(i)} is not in [0, ${J})`);
    }
  }
}

/**
 * Checks a per-frame series: array-like, all finite, and of length `frames`
 * (any length >= 1 when `frames` is null). Returns its length.
 */
export function checkPerFrame(a: ArrayLike<number>, frames: number | null, field: string): number {
  if (a === null || typeof a !== 'object' || typeof a.length !== 'number') {
    throw new MetricsError(field, `expected an array of ${frames ?? 'per-frame'} numbers`);
  }
  if (frames === null && a.length === 0) throw new MetricsError(field, 'expected at least one frame');
  if (frames !== null && a.length !== frames) {
    throw new MetricsError(field, `has length ${a.length}, expected one value per frame (${frames})`);
  }
  const bad = firstNonFinite(a);
  if (bad >= 0) throw new MetricsError(field, `non-finite value ${a[bad]} at frame ${bad}`);
  return a.length;
}

/** Checks a threshold option: finite and > 0 (or >= 0 when `allowZero`). */
export function checkPositive(v: number, field: string, allowZero = false): void {
  if (typeof v !== 'number' || !Number.isFinite(v) || v < 0 || (!allowZero && v === 0)) {
    throw new MetricsError(field, `expected a finite number ${allowZero ? '>= 0' : '> 0'}, got ${String(v)}`);
  }
}

function firstNonFinite(a: ArrayLike<number>): number {
  for (let i = 0; i < a.length; i++) if (!Number.isFinite(a[i])) return i;
  return -1;
}

/** Euclidean distance between the 3-vectors at offsets ia of a and ib of b. */
export function dist3(a: ArrayLike<number>, ia: number, b: ArrayLike<number>, ib: number): number {
  const dx = a[ia] - b[ib];
  const dy = a[ia + 1] - b[ib + 1];
  const dz = a[ia + 2] - b[ib + 2];
  return Math.sqrt(dx * dx + dy * dy + dz * dz);
}

/** Mean distance (m) between the J joints of frame t of a and of b (both frames × J × 3). */
export function frameMeanDistance(a: Float64Array, b: Float64Array, J: number, t: number): number {
  let s = 0;
  for (let j = 0; j < J; j++) s += dist3(a, 3 * (t * J + j), b, 3 * (t * J + j));
  return s / J;
}

/** Mean distance (m) of frame t's first `n` joints after moving both poses' joint `root` to the origin. */
export function rootRelativeDistance(a: ArrayLike<number>, b: ArrayLike<number>, J: number, t: number, root = 0, n = J): number {
  const r = 3 * (t * J + root);
  let s = 0;
  for (let j = 0; j < n; j++) {
    const i = 3 * (t * J + j);
    const dx = a[i] - a[r] - (b[i] - b[r]);
    const dy = a[i + 1] - a[r + 1] - (b[i + 1] - b[r + 1]);
    const dz = a[i + 2] - a[r + 2] - (b[i + 2] - b[r + 2]);
    s += Math.sqrt(dx * dx + dy * dy + dz * dz);
  }
  return s / n;
}

/** The first `frames` frames of a motion (a view, no copy). */
export function firstFrames(m: MetricMotion, frames: number): MetricMotion {
  const perFrame = m.joints.length / m.frames;
  return { fps: m.fps, frames, joints: m.joints.subarray(0, frames * perFrame) };
}

/** Mean of a non-empty array. */
export function mean(a: ArrayLike<number>): number {
  let s = 0;
  for (let i = 0; i < a.length; i++) s += a[i];
  return s / a.length;
}

/** Maximum of a non-empty array. */
export function max(a: ArrayLike<number>): number {
  let m = -Infinity;
  for (let i = 0; i < a.length; i++) if (a[i] > m) m = a[i];
  return m;
}
