// Accuracy of an output motion against its reference (definitions and
// sources in docs/metrics.md). Distances in mm, accelerations in mm/frame².
import { quatAngle, quatFromAxisAngleAt } from '../motion/rotation';
import { checkJointIndices, checkPair, dist3, frameMeanDistance, mean, MetricsError, requireFrames, rootRelativeDistance, SMPL_PELVIS, type MetricMotion } from './motion';
import { applySimilarity, similarityAlign } from './procrustes';

const MM = 1000;

export interface AccuracyOptions {
  /** joint subtracted for the root-relative MPJPE; default SMPL pelvis (0) */
  rootJoint?: number;
}

/** Global MPJPE per frame (mm): mean joint distance in world coordinates. */
export function globalMpjpePerFrame(output: MetricMotion, reference: MetricMotion): Float64Array {
  const J = checkPair(output, reference);
  const e = new Float64Array(output.frames);
  for (let t = 0; t < output.frames; t++) e[t] = MM * frameMeanDistance(output.joints, reference.joints, J, t);
  return e;
}

/** Root-relative MPJPE per frame (mm): both poses translated so their root joint is at the origin. */
export function mpjpePerFrame(output: MetricMotion, reference: MetricMotion, opts: AccuracyOptions = {}): Float64Array {
  const J = checkPair(output, reference);
  const root = opts.rootJoint ?? SMPL_PELVIS;
  checkJointIndices([root], J, 'options.rootJoint');
  const e = new Float64Array(output.frames);
  for (let t = 0; t < output.frames; t++) e[t] = MM * rootRelativeDistance(output.joints, reference.joints, J, t, root);
  return e;
}

/** PA-MPJPE per frame (mm): the output pose similarity-aligned (scale, rotation, translation) to the reference pose. */
export function paMpjpePerFrame(output: MetricMotion, reference: MetricMotion): Float64Array {
  const J = checkPair(output, reference);
  const e = new Float64Array(output.frames);
  for (let t = 0; t < output.frames; t++) {
    const off = 3 * t * J;
    const aligned = applySimilarity(similarityAlign(output.joints, reference.joints, J, off, off), output.joints, J, off);
    let s = 0;
    for (let j = 0; j < J; j++) s += dist3(aligned, 3 * j, reference.joints, off + 3 * j);
    e[t] = (MM * s) / J;
  }
  return e;
}

/**
 * Acceleration error per interior frame t = 1 … T−2 (mm/frame²): mean over
 * joints of |a_out − a_ref| with a = x[t−1] − 2·x[t] + x[t+1] on world positions.
 */
export function accelErrorPerFrame(output: MetricMotion, reference: MetricMotion): Float64Array {
  const J = checkPair(output, reference);
  requireFrames(output, 'output', 3, 'acceleration error');
  const o = output.joints;
  const r = reference.joints;
  const n = 3 * J;
  const e = new Float64Array(output.frames - 2);
  for (let t = 1; t < output.frames - 1; t++) {
    let s = 0;
    for (let j = 0; j < J; j++) {
      let sq = 0;
      for (let k = 0; k < 3; k++) {
        const i = t * n + 3 * j + k;
        const d = o[i - n] - 2 * o[i] + o[i + n] - (r[i - n] - 2 * r[i] + r[i + n]);
        sq += d * d;
      }
      s += Math.sqrt(sq);
    }
    e[t - 1] = (MM * s) / J;
  }
  return e;
}

/** Mean global MPJPE (mm). */
export function globalMpjpe(output: MetricMotion, reference: MetricMotion): number {
  return mean(globalMpjpePerFrame(output, reference));
}

/** Mean root-relative MPJPE (mm). */
export function mpjpe(output: MetricMotion, reference: MetricMotion, opts: AccuracyOptions = {}): number {
  return mean(mpjpePerFrame(output, reference, opts));
}

/** Mean PA-MPJPE (mm). */
export function paMpjpe(output: MetricMotion, reference: MetricMotion): number {
  return mean(paMpjpePerFrame(output, reference));
}

/** Mean acceleration error (mm/frame²). */
export function accelError(output: MetricMotion, reference: MetricMotion): number {
  return mean(accelErrorPerFrame(output, reference));
}

/**
 * SMPL joints the physical character moves (the paper's Table 1: hips, knees,
 * ankles, the three spine joints, neck, head, collars, shoulders, elbows);
 * feet, wrists and hands are fixed, so their angles are no tracking error.
 */
export const SMPL_BODY_JOINTS: readonly number[] = [1, 2, 3, 4, 5, 6, 7, 8, 9, 12, 13, 14, 15, 16, 17, 18, 19];

/**
 * Mean joint-angle error (degrees) of the body joints: per frame and joint
 * the angle of the rotation between the output's and the reference's local
 * rotation, averaged. Poses are SMPL axis-angle, frames × 72.
 */
export function jointAngleError(output: Float64Array, reference: Float64Array, frames: number, joints = SMPL_BODY_JOINTS): number {
  if (!(Number.isInteger(frames) && frames >= 1)) throw new MetricsError('frames', `expected an integer >= 1, got ${String(frames)}`);
  for (const [p, name] of [[output, 'output.poses'], [reference, 'reference.poses']] as const) {
    if (!(p instanceof Float64Array) || p.length < frames * 72) throw new MetricsError(name, `expected a Float64Array of at least ${frames} × 72 axis-angle values`);
  }
  let s = 0;
  for (let t = 0; t < frames; t++) {
    for (const j of joints) s += quatAngle(quatFromAxisAngleAt(output, 72 * t + 3 * j), quatFromAxisAngleAt(reference, 72 * t + 3 * j));
  }
  return (s / (frames * joints.length)) * (180 / Math.PI);
}
