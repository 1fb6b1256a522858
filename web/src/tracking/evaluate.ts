// A tracking result measured against its reference with the shared metrics
// (web/src/metrics): both as SMPL joint positions of the same skeleton, and
// both on the same floor, with the lowest point of the character's geometry
// from the engine for each (posed kinematically for the reference).
import type { Sim } from '../engine/core';
import { trackingReport, type TrackingReport } from '../metrics/index';
import { fkAll } from '../motion/fk';
import type { ReferenceMotion } from '../motion/types';
import { physicalToReference } from './export';
import type { TrackingReference } from './reference';
import type { PhysicalMotion } from './tracker';

/** Lowest body point per frame of a qpos sequence (frames × nq). */
export function lowestPoints(sim: Sim, qpos: Float64Array, nq: number, frames: number): Float64Array {
  const state = new Float64Array(sim.dims.state);
  const out = new Float64Array(frames);
  for (let f = 0; f < frames; f++) {
    state.set(qpos.subarray(f * nq, (f + 1) * nq), 1);
    sim.setState(state);
    out[f] = sim.lowestPoint();
  }
  return out;
}

/** The reference on the simulator's floor, frames [first, first + frames). */
export function referenceOnFloor(ref: TrackingReference, first: number, frames: number): ReferenceMotion {
  const m = ref.motion;
  const trans = m.trans.slice(3 * first, 3 * (first + frames));
  for (let f = 0; f < frames; f++) trans[3 * f + 2] += ref.groundShift;
  return { ...m, frames, trans, poses: m.poses.slice(72 * first, 72 * (first + frames)) };
}

export function evaluateTracking(result: PhysicalMotion, ref: TrackingReference, sim: Sim): TrackingReport {
  const out = physicalToReference(result, ref);
  const input = referenceOnFloor(ref, result.first, result.frames);
  const failed = new Uint8Array(result.frames);
  for (const f of result.failedFrames) failed[f] = 1;
  return trackingReport(
    { fps: out.fps, frames: out.frames, joints: fkAll(out) },
    { fps: input.fps, frames: input.frames, joints: fkAll(input) },
    {
      outputLowest: lowestPoints(sim, result.qpos, result.nq, result.frames),
      referenceLowest: lowestPoints(sim, ref.qpos.subarray(result.first * ref.nq), ref.nq, result.frames),
      failed,
    },
  );
}
