// Success of a tracking run and success rate over seeds (docs/metrics.md).
import { checkMotion, checkPositive, frameMeanDistance, MetricsError, rootRelativeDistance, type MetricMotion } from './motion';

/**
 * Distance criterion of PHC (Luo et al. 2023): a run has failed once the mean
 * world-space joint distance to the reference exceeds 0.5 m in any frame.
 */
export const FALL_DISTANCE = 0.5;

/** A frame falls when the pelvis is this far (m) below the reference pelvis (the tracker's fallDrop). */
export const FALL_DROP = 0.35;

/**
 * The off-track rule: a run fails inside any stretch of OFF_TRACK_WINDOW
 * frames (1 s at 30 Hz) whose mean root-relative MPJPE over the body joints
 * 0..OFF_TRACK_JOINTS-1 (SMPL's 22, hands left out) is above OFF_TRACK_MPJPE.
 * It catches an upright body in another pose, which neither the pelvis test
 * nor PHC's 0.5 m test sees: such outputs measured 204–655 mm in their worst
 * window, good runs 48–132 mm (docs/metrics.md, "Success").
 */
export const OFF_TRACK_WINDOW = 30;
export const OFF_TRACK_MPJPE = 0.15;
export const OFF_TRACK_JOINTS = 22;

/** z of the standard normal for a two-sided 95 % interval. */
export const Z95 = 1.959963984540054;

export interface SuccessOptions {
  /** mean joint distance (m) above which the run fails; default FALL_DISTANCE */
  fallDistance?: number;
  /** pelvis drop (m) below the reference pelvis that counts as a fall; default FALL_DROP */
  fallDrop?: number;
  /** per output frame, the tracker's own failure flag (a frame it gave up on); optional */
  failed?: ArrayLike<boolean | number>;
}

export type RunFailure = 'fall' | 'distance' | 'off-track' | 'tracker' | 'incomplete';

export interface RunOutcome {
  /** the character tracked every reference frame: no fall, never far from it, never off track */
  success: boolean;
  /** first frame that counts as failed (an off-track window's first frame), or null on success */
  failedAt: number | null;
  /**
   * why: 'fall' (pelvis down), 'distance' (joints over fallDistance away),
   * 'off-track' (a window of another pose), 'tracker' (a frame it gave up on),
   * 'incomplete' (the output is shorter than the reference)
   */
  reason: RunFailure | null;
  /** the worst OFF_TRACK_WINDOW-frame mean root-relative MPJPE (mm) of the body joints; null with no frame */
  worstWindowMm: number | null;
}

/**
 * First frame of the first window of `window` consecutive values whose mean
 * is above `bound`, and the worst window mean; a series shorter than the
 * window is one window. The tracker's online test and runOutcome use it.
 */
export function offTrackWindow(perFrame: ArrayLike<number>, bound = OFF_TRACK_MPJPE, window = OFF_TRACK_WINDOW): { first: number | null; worst: number } {
  const n = perFrame.length;
  const w = Math.min(window, n);
  let first: number | null = null;
  let worst = -Infinity;
  let sum = 0;
  for (let t = 0; t < n; t++) {
    sum += perFrame[t];
    if (t >= w) sum -= perFrame[t - w];
    if (t < w - 1) continue;
    const m = sum / w;
    if (m > worst) worst = m;
    if (first === null && m > bound) first = t - w + 1;
  }
  return { first, worst };
}

/**
 * One run, the one definition every caller uses (the tracker's own result,
 * the CLI, the app, batch, the evaluation): success when the output covers
 * every reference frame and no frame falls (pelvis over `fallDrop` below the
 * reference's), is over `fallDistance` from the reference on average, lies in
 * an off-track window, or was given up by the tracker. Both motions are SMPL
 * joints on the same floor; the output may be shorter than the reference.
 */
export function runOutcome(output: MetricMotion, reference: MetricMotion, opts: SuccessOptions = {}): RunOutcome {
  const J = checkMotion(output, 'output');
  const Jr = checkMotion(reference, 'reference');
  if (J !== Jr) throw new MetricsError('output.joints', `has ${J} joints per frame, reference has ${Jr}`);
  if (output.frames > reference.frames) {
    throw new MetricsError('output.frames', `is ${output.frames}, more than the reference's ${reference.frames}`);
  }
  const far = opts.fallDistance ?? FALL_DISTANCE;
  checkPositive(far, 'options.fallDistance');
  const drop = opts.fallDrop ?? FALL_DROP;
  checkPositive(drop, 'options.fallDrop');
  const flags = opts.failed;
  if (flags !== undefined && (flags === null || typeof flags !== 'object' || flags.length !== output.frames)) {
    throw new MetricsError('options.failed', `expected one flag per output frame (${output.frames})`);
  }
  const body = Math.min(J, OFF_TRACK_JOINTS);
  const perFrame = new Float64Array(output.frames);
  for (let t = 0; t < output.frames; t++) perFrame[t] = rootRelativeDistance(output.joints, reference.joints, J, t, 0, body);
  const window = offTrackWindow(perFrame);
  const worstWindowMm = 1000 * window.worst;
  const fail = (failedAt: number, reason: RunFailure): RunOutcome => ({ success: false, failedAt, reason, worstWindowMm });
  for (let t = 0; t < output.frames; t++) {
    if (window.first === t) return fail(t, 'off-track');
    if (flags?.[t]) return fail(t, 'tracker');
    const pelvis = 3 * t * J + 2;
    if (output.joints[pelvis] < reference.joints[pelvis] - drop) return fail(t, 'fall');
    if (frameMeanDistance(output.joints, reference.joints, J, t) > far) return fail(t, 'distance');
  }
  if (output.frames < reference.frames) return fail(output.frames, 'incomplete');
  return { success: true, failedAt: null, reason: null, worstWindowMm };
}

export interface Interval {
  low: number;
  high: number;
}

/** Wilson score interval for k successes in n trials (Wilson 1927); z defaults to 95 %. */
export function wilsonInterval(k: number, n: number, z = Z95): Interval {
  if (!Number.isInteger(n) || n < 1) throw new MetricsError('trials', `expected an integer >= 1, got ${String(n)}`);
  if (!Number.isInteger(k) || k < 0 || k > n) {
    throw new MetricsError('successes', `expected an integer in [0, ${n}], got ${String(k)}`);
  }
  checkPositive(z, 'z');
  const p = k / n;
  const z2 = z * z;
  const denom = 1 + z2 / n;
  const centre = (p + z2 / (2 * n)) / denom;
  const half = (z / denom) * Math.sqrt((p * (1 - p)) / n + z2 / (4 * n * n));
  // at k = 0 (k = n) the bound is 0 (1) in exact arithmetic: do not let rounding move it
  return { low: k === 0 ? 0 : centre - half, high: k === n ? 1 : centre + half };
}

export interface SuccessRate {
  trials: number;
  successes: number;
  /** successes / trials */
  rate: number;
  /** Wilson 95 % interval of the rate */
  ci95: Interval;
}

/** Success rate over M runs (e.g. seeds) with its Wilson 95 % interval. */
export function successRate(outcomes: readonly boolean[]): SuccessRate {
  if (!Array.isArray(outcomes) || outcomes.length === 0) {
    throw new MetricsError('outcomes', 'expected a non-empty array of run outcomes');
  }
  outcomes.forEach((o, i) => {
    if (typeof o !== 'boolean') throw new MetricsError(`outcomes[${i}]`, `expected a boolean, got ${String(o)}`);
  });
  const successes = outcomes.filter((o) => o).length;
  const trials = outcomes.length;
  return { trials, successes, rate: successes / trials, ci95: wilsonInterval(successes, trials) };
}
