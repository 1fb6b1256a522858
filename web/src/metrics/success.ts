// Success of a tracking run and success rate over seeds (docs/metrics.md).
import { checkMotion, checkPositive, frameMeanDistance, MetricsError, type MetricMotion } from './motion';

/**
 * Fall criterion of PHC (Luo et al. 2023): a run has failed once the mean
 * world-space joint distance to the reference exceeds 0.5 m in any frame.
 */
export const FALL_DISTANCE = 0.5;

/** z of the standard normal for a two-sided 95 % interval. */
export const Z95 = 1.959963984540054;

export interface SuccessOptions {
  /** mean joint distance (m) above which the character counts as fallen; default FALL_DISTANCE */
  fallDistance?: number;
  /** per output frame, the tracker's own failure flag (e.g. every candidate fell); optional */
  failed?: ArrayLike<boolean | number>;
}

export interface RunOutcome {
  /** the character tracked every reference frame without a fall */
  success: boolean;
  /** first frame that counts as failed, or null on success */
  failedAt: number | null;
  /** why it failed: 'fall' (too far from the reference), 'tracker' (flagged), 'incomplete' (output shorter) */
  reason: 'fall' | 'tracker' | 'incomplete' | null;
}

/**
 * One run: success when the output covers every reference frame, no frame is
 * flagged failed, and the mean joint distance stays within `fallDistance`.
 * The output may be shorter than the reference (a tracker that stopped).
 */
export function runOutcome(output: MetricMotion, reference: MetricMotion, opts: SuccessOptions = {}): RunOutcome {
  const J = checkMotion(output, 'output');
  const Jr = checkMotion(reference, 'reference');
  if (J !== Jr) throw new MetricsError('output.joints', `has ${J} joints per frame, reference has ${Jr}`);
  if (output.frames > reference.frames) {
    throw new MetricsError('output.frames', `is ${output.frames}, more than the reference's ${reference.frames}`);
  }
  const fall = opts.fallDistance ?? FALL_DISTANCE;
  checkPositive(fall, 'options.fallDistance');
  const flags = opts.failed;
  if (flags !== undefined && (flags === null || typeof flags !== 'object' || flags.length !== output.frames)) {
    throw new MetricsError('options.failed', `expected one flag per output frame (${output.frames})`);
  }
  for (let t = 0; t < output.frames; t++) {
    if (flags?.[t]) return { success: false, failedAt: t, reason: 'tracker' };
    if (frameMeanDistance(output.joints, reference.joints, J, t) > fall) return { success: false, failedAt: t, reason: 'fall' };
  }
  if (output.frames < reference.frames) return { success: false, failedAt: output.frames, reason: 'incomplete' };
  return { success: true, failedAt: null, reason: null };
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
