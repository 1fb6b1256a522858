// A tracking result measured against its reference with the shared metrics
// (web/src/metrics): both as SMPL joint positions of the same skeleton, and
// both on the same floor, with the lowest point of the character's geometry
// from the engine for each (posed kinematically for the reference).
import type { CharacterDescription, Sim } from '../engine/core';
import {
  balance, BALANCE_TOLERANCE, firstFrames, isUnbalanced, mpjpe, runOutcome, SUPPORT_HEIGHT, trackingReport, type MetricMotion, type RunOutcome, type TrackingReport,
} from '../metrics/index';
import { fkAll } from '../motion/fk';
import type { ReferenceMotion } from '../motion/types';
import { physicalToReference } from './export';
import { clearances, FRAME_RATE, velocitiesOf, type TrackingReference } from './reference';
import type { PhysicalMotion } from './tracker';

/** Lowest body point per frame of the result and of its reference span, on z = 0. */
export function lowestPoints(result: PhysicalMotion, ref: TrackingReference, sim: Sim): { output: Float64Array; reference: Float64Array } {
  return {
    output: clearances(sim, result.qpos.subarray(0, result.frames * result.nq), result.nq),
    reference: clearances(sim, ref.qpos.subarray(result.first * ref.nq, (result.first + result.frames) * ref.nq), ref.nq),
  };
}

/**
 * Per frame of a 30 Hz qpos sequence on the floor z = 0: how far the centre
 * of pressure its motion needs lies from the body's support (m; the engine's
 * zero-moment-point test, Sim.balance; Infinity: no support, NaN: a hop).
 * Velocities and accelerations are central differences, as the reference's
 * velocities are, so the support is that of the frames they span (f − 1, f,
 * f + 1); with fewer than 3 frames there is no acceleration (NaN).
 */
export function balanceOutside(sim: Sim, qpos: Float64Array, desc: CharacterDescription): Float64Array {
  const { nq, nv } = desc;
  const frames = qpos.length / nq;
  const out = new Float64Array(frames).fill(NaN);
  if (frames < 3) return out;
  const qvel = velocitiesOf(qpos, frames, desc);
  const state = new Float64Array(sim.dims.state);
  const qacc = new Float64Array(nv);
  const window = new Float64Array(2 * nq);
  for (let f = 0; f < frames; f++) {
    const a = Math.max(f - 1, 0);
    const b = Math.min(f + 1, frames - 1);
    for (let k = 0; k < nv; k++) qacc[k] = ((qvel[b * nv + k] - qvel[a * nv + k]) * FRAME_RATE) / (b - a);
    state.set(qpos.subarray(f * nq, (f + 1) * nq), 1);
    state.set(qvel.subarray(f * nv, (f + 1) * nv), 1 + nq);
    sim.setState(state);
    // the support of the frames the differences span, not of frame f alone
    window.set(qpos.subarray(a * nq, (a + 1) * nq), 0);
    window.set(qpos.subarray(b * nq, (b + 1) * nq), nq);
    out[f] = sim.balance(qacc, SUPPORT_HEIGHT, window).outside;
  }
  return out;
}

/** Sorted frame numbers as runs, the first `max` of them: "20–24, 39, 43–44, …". */
export function frameRuns(frames: readonly number[], max = 6): string {
  const runs: string[] = [];
  for (let i = 0; i < frames.length; ) {
    let j = i;
    while (j + 1 < frames.length && frames[j + 1] === frames[j] + 1) j++;
    runs.push(i === j ? `${frames[i]}` : `${frames[i]}–${frames[j]}`);
    i = j + 1;
  }
  return runs.length > max ? `${runs.slice(0, max).join(', ')}, …` : runs.join(', ');
}

/**
 * The summary of the input's balance (mocon track), from inputBalance's
 * distances: how many frames the character cannot perform as given, and
 * which (frame numbers of the result, as the failed frames are).
 */
export function inputBalanceNote(outside: Float64Array): string {
  if (outside.length < 3) return 'not measured (fewer than 3 frames)';
  const b = balance(outside);
  if (b.ratio === null) return 'no frame needs support (all hops)';
  const none = b.unsupported > 0 ? `, ${b.unsupported} of them with no body point within ${SUPPORT_HEIGHT * 100} cm of the floor` : '';
  const where: number[] = [];
  outside.forEach((d, f) => { if (isUnbalanced(d)) where.push(f); });
  return `unbalanced in ${b.unbalanced} of ${b.frames} frames${where.length ? ` (${frameRuns(where)})` : ''}: ` +
    `the centre of pressure they need is over ${BALANCE_TOLERANCE * 100} cm off the support${none}, the character cannot perform them as given`;
}

/** The reference on the simulator's floor, frames [first, first + frames). */
export function referenceOnFloor(ref: TrackingReference, first: number, frames: number): ReferenceMotion {
  const m = ref.motion;
  const trans = m.trans.slice(3 * first, 3 * (first + frames));
  for (let f = 0; f < frames; f++) trans[3 * f + 2] += ref.groundShift;
  return { ...m, frames, trans, poses: m.poses.slice(72 * first, 72 * (first + frames)) };
}

/**
 * Per frame of the result's reference span: balanceOutside of the input (m).
 * Only the input: the output is simulated, so the floor's forces are on its
 * support by construction, and from its 30 Hz frames the test sees the
 * within-frame impacts of a jittery run rather than its balance
 * (docs/metrics.md).
 */
export function inputBalance(result: PhysicalMotion, ref: TrackingReference, sim: Sim): Float64Array {
  return balanceOutside(sim, ref.qpos.subarray(result.first * ref.nq, (result.first + result.frames) * ref.nq), ref.description);
}

/**
 * What the success rule and the metrics compare: the output and the input
 * as SMPL joints on the simulator's floor, and their poses. The input spans
 * every frame the run was to track (from its first), so an output that
 * stopped early is seen as incomplete.
 */
export function runMotions(result: PhysicalMotion, ref: TrackingReference): {
  output: MetricMotion; input: MetricMotion; poses: { output: Float64Array; reference: Float64Array }; failed: Uint8Array;
} {
  const out = physicalToReference(result, ref);
  const last = Math.min(ref.frames - 1, result.settings.last);
  const input = referenceOnFloor(ref, result.first, Math.max(result.frames, last - result.first + 1));
  const failed = new Uint8Array(result.frames);
  for (const f of result.failedFrames) failed[f] = 1;
  return {
    output: { fps: out.fps, frames: out.frames, joints: fkAll(out) },
    input: { fps: input.fps, frames: input.frames, joints: fkAll(input) },
    poses: { output: out.poses, reference: input.poses },
    failed,
  };
}

/** The one success rule (runOutcome) applied to a tracking result: what result.outcome holds. */
export function judgeRun(result: PhysicalMotion, ref: TrackingReference): RunOutcome {
  const { output, input, failed } = runMotions(result, ref);
  return runOutcome(output, input, { fallDrop: result.settings.fallDrop, failed });
}

/** `lowest`, `balance`: lowestPoints(…), inputBalance(…) when the caller has them already. */
export function evaluateTracking(
  result: PhysicalMotion, ref: TrackingReference, sim: Sim,
  lowest = lowestPoints(result, ref, sim), balance = inputBalance(result, ref, sim),
): TrackingReport {
  const { output, input, poses, failed } = runMotions(result, ref);
  return trackingReport(output, input, {
    outputLowest: lowest.output,
    referenceLowest: lowest.reference,
    referenceBalance: balance,
    fallDrop: result.settings.fallDrop,
    poses,
    failed,
  });
}

/**
 * The root-relative MPJPE (mm) of a result against another reference of the
 * same span, e.g. the clean motion a noisy input was made from: the report's
 * mpjpeMm without the rest of the report (the input's balance, plausibility).
 */
export function mpjpeAgainst(result: PhysicalMotion, ref: TrackingReference): number {
  const { output, input } = runMotions(result, ref);
  return mpjpe(output, firstFrames(input, output.frames));
}

/**
 * The first frame (index into the result) whose pelvis is more than `drop`
 * (the run's own `fallDrop`) below the reference's: the tracker's fall test
 * applied to the output, so that a run that failed on its cost bound but
 * kept standing is told apart from one that fell. null: it never fell.
 */
export function firstFall(result: PhysicalMotion, ref: TrackingReference, drop = result.settings.fallDrop): number | null {
  for (let f = 0; f < result.frames; f++) {
    if (result.qpos[f * result.nq + 2] < ref.qpos[(result.first + f) * ref.nq + 2] - drop) return f;
  }
  return null;
}

/** What a failed run's summary adds after its failed frames (CLI and app): where it fell, or that it did not. */
export function fallNote(fellAt: number | null): string {
  return fellAt === null ? ' (it did not fall: given up on its cost bound or off track)' : ` (fell at ${fellAt})`;
}
