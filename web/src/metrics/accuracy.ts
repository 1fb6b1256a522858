// Accuracy of an output motion against its reference (definitions and
// sources in docs/metrics.md). Distances in mm, accelerations in mm/frame².
import { checkJointIndices, checkPair, dist3, frameMeanDistance, mean, requireFrames, SMPL_PELVIS, type MetricMotion } from './motion';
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
  const o = output.joints;
  const r = reference.joints;
  const e = new Float64Array(output.frames);
  for (let t = 0; t < output.frames; t++) {
    const ro = 3 * (t * J + root);
    let s = 0;
    for (let j = 0; j < J; j++) {
      const i = 3 * (t * J + j);
      const dx = o[i] - o[ro] - (r[i] - r[ro]);
      const dy = o[i + 1] - o[ro + 1] - (r[i + 1] - r[ro + 1]);
      const dz = o[i + 2] - o[ro + 2] - (r[i + 2] - r[ro + 2]);
      s += Math.sqrt(dx * dx + dy * dy + dz * dz);
    }
    e[t] = (MM * s) / J;
  }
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
