// The learned prior as the tracker's sampling Distribution (Neural MoCon, Huang et al.,
// CVPR 2022, supplementary Sec. 1):
// per start state, mean and std of the 51-D target-pose offset from the
// network. The network input is built here, once, for both hosts; how the
// network is run (in-process in Node, the prior worker in the browser) is
// the `run` the caller brings.
import { TARGET_DOF } from '../engine/core';
import type { TrackingReference } from '../tracking/reference';
import type { Distribution } from '../tracking/tracker';
import type { PriorInputs, PriorOutputs } from './model';
import { STATE_DIM, stateVector } from './state';

export type PriorRun = (x: PriorInputs) => Promise<PriorOutputs>;

/**
 * The network input for K start states (simulator states of `stateSize`
 * numbers each: [time, qpos, qvel, …]) going from reference frame t to t + 1,
 * exactly as the pseudo ground truth stored it (web/src/prior/pseudo-gt.ts).
 */
export function priorInputs(ref: TrackingReference, t: number, states: Float64Array, k: number): PriorInputs {
  const { nq, nv, description: desc } = ref;
  const stateSize = states.length / k;
  const s64 = new Float64Array(k * STATE_DIM);
  for (let i = 0; i < k; i++) stateVector(desc, states, i * stateSize + 1, states, i * stateSize + 1 + nq, s64, i * STATE_DIM);
  const one = (f: number): Float32Array => {
    const v = new Float64Array(STATE_DIM);
    stateVector(desc, ref.qpos, f * nq, ref.qvel, f * nv, v, 0);
    const rows = new Float32Array(k * STATE_DIM);
    for (let i = 0; i < k; i++) rows.set(v, i * STATE_DIM);
    return rows;
  };
  return { rows: k, state: Float32Array.from(s64), reference_prev: one(t), reference: one(t + 1) };
}

export function priorDistribution(run: PriorRun): Distribution {
  return async (ref, t, states, k) => {
    const out = await run(priorInputs(ref, t, states, k));
    if (out.mean.length !== k * TARGET_DOF || out.std.length !== k * TARGET_DOF) {
      throw new Error(`prior: expected ${k} × ${TARGET_DOF} means and stds, got ${out.mean.length} and ${out.std.length}`);
    }
    return { mean: Float64Array.from(out.mean), std: Float64Array.from(out.std) };
  };
}
