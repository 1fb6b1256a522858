// The kinematic reference in the character's own coordinates: per 30 Hz
// frame the generalised position (qpos) and velocity (qvel) that the sampler
// compares against, and the 240 Hz PD reference between two frames.
//
// Because every body frame of the character is the SMPL T-pose frame
// (docs/character.md), an SMPL pose maps to qpos without conversion: the root
// quaternion is the global orientation, each ball joint's quaternion its
// local rotation, and the pelvis sits at trans + J_pelvis.
import type { Character, CharacterDescription, SceneSdf, Sim } from '../engine/core';
import * as MC from '../engine/mc';
import { resample } from '../motion/process';
import {
  quatConj, quatFromAxisAngleAt, quatMul, quatSlerp, axisAngleFromQuat, type Quat,
} from '../motion/rotation';
import { SMPL_JOINTS, type CentreOfMass, type ReferenceMotion } from '../motion/types';
import { fkQpos } from '../motion/fk';
import { footContacts } from '../metrics/plausibility';

export const FRAME_RATE = 30;

/** The motion at the tracker's 30 Hz (itself when it is already). */
export function at30Hz(motion: ReferenceMotion): ReferenceMotion {
  return Math.abs(motion.fps - FRAME_RATE) < 1e-9 ? motion : resample(motion, FRAME_RATE);
}
/** 240 Hz / 30 Hz control steps per frame, and the PD targets of a frame's steps (CONTROL_STEPS × 17 quaternions), as mocon.h has them */
export const { CONTROL_STEPS, STEP_QUATS } = MC;

export interface TrackingReference {
  frames: number;
  nq: number;
  nv: number;
  /** frames × nq */
  qpos: Float64Array;
  /** frames × nv, central differences */
  qvel: Float64Array;
  /** metres added to z to put the clip on its floor (z = 0 or the scene) by its floor rule */
  groundShift: number;
  /** the rule that placed it */
  floor: FloorRule;
  /** pelvis rest joint of the character (SMPL frame) */
  pelvisRest: [number, number, number];
  /** the 30 Hz motion the reference was made from */
  motion: ReferenceMotion;
  description: CharacterDescription;
}

function quatAt(q: Float64Array, offset: number): Quat {
  return [q[offset], q[offset + 1], q[offset + 2], q[offset + 3]];
}

/** log(a⁻¹ b): the rotation from a to b as a local (body-frame) vector. */
function localDelta(a: Quat, b: Quat): [number, number, number] {
  let d = quatMul(quatConj(a), b);
  if (d[0] < 0) d = [-d[0], -d[1], -d[2], -d[3]];
  return axisAngleFromQuat(d);
}

/** qpos of one SMPL pose (72 axis-angle + 3 translation) for the character. */
export function poseToQpos(
  desc: CharacterDescription, pelvisRest: readonly number[], poses: ArrayLike<number>, pOff: number,
  trans: ArrayLike<number>, tOff: number, zShift: number, out: Float64Array, qOff = 0,
): void {
  out[qOff] = trans[tOff] + pelvisRest[0];
  out[qOff + 1] = trans[tOff + 1] + pelvisRest[1];
  out[qOff + 2] = trans[tOff + 2] + pelvisRest[2] + zShift;
  out.set(quatFromAxisAngleAt(poses, pOff), qOff + 3);
  for (const j of desc.joints) out.set(quatFromAxisAngleAt(poses, pOff + 3 * j.smpl), qOff + j.qposadr);
}

/** The character's centre of mass for an SMPL pose, from `sim` (a simulation of `character`, whose state each call overwrites). */
export function centreOfMassOf(character: Character, sim: Sim): CentreOfMass {
  const desc = character.description;
  const pelvisRest = Array.from(character.restJoints.subarray(0, 3));
  const state = new Float64Array(sim.dims.state);
  return (pose, trans) => {
    poseToQpos(desc, pelvisRest, pose, 0, trans, 0, 0, state, 1);
    sim.setState(state);
    return sim.centreOfMass();
  };
}

/**
 * Per frame of a qpos sequence (frames × nq): how far the body's shapes are
 * above the scene of `sdf` (negative: inside it), or without one the height
 * of its lowest point above z = 0.
 */
export function clearances(sim: Sim, qpos: Float64Array, nq: number, sdf?: SceneSdf | null): Float64Array {
  const state = new Float64Array(sim.dims.state);
  const out = new Float64Array(Math.floor(qpos.length / nq));
  for (let f = 0; f < out.length; f++) {
    state.set(qpos.subarray(f * nq, (f + 1) * nq), 1);
    sim.setState(state);
    out[f] = sdf ? sim.sceneClearance(sdf) : sim.lowestPoint();
  }
  return out;
}

/**
 * Raises (or lowers) every frame's root of `qpos` in place so the clip's
 * lowest clearance is `target`; returns the height added. Over a scene a
 * lift changes which point is lowest, so it repeats (a few rounds, each
 * exact where the ground is flat); over z = 0 one round is exact.
 */
export function liftOntoGround(sim: Sim, qpos: Float64Array, nq: number, sdf?: SceneSdf | null, target = 0): number {
  let shift = 0;
  for (let round = 0; round < (sdf ? 8 : 1); round++) {
    const d = target - clearances(sim, qpos, nq, sdf).reduce((a, b) => Math.min(a, b), Infinity);
    for (let o = 2; o < qpos.length; o += nq) qpos[o] += d;
    shift += d;
    if (Math.abs(d) < 1e-4) break;
  }
  return shift;
}

/**
 * Generalised velocities of a qpos sequence at 30 Hz as MuJoCo defines them
 * (root linear velocity in the world frame, angular velocities in body
 * frames): central differences, one-sided at the ends.
 */
export function velocitiesOf(qpos: Float64Array, frames: number, desc: CharacterDescription): Float64Array {
  const { nq, nv } = desc;
  const qvel = new Float64Array(frames * nv);
  for (let f = 0; f < frames; f++) {
    const a = Math.max(f - 1, 0);
    const b = Math.min(f + 1, frames - 1);
    const dt = (b - a) / FRAME_RATE;
    if (dt === 0) continue;
    const v = qvel.subarray(f * nv, f * nv + nv);
    for (let k = 0; k < 3; k++) v[k] = (qpos[b * nq + k] - qpos[a * nq + k]) / dt;
    const root = localDelta(quatAt(qpos, a * nq + 3), quatAt(qpos, b * nq + 3));
    for (let k = 0; k < 3; k++) v[3 + k] = root[k] / dt;
    for (const j of desc.joints) {
      const w = localDelta(quatAt(qpos, a * nq + j.qposadr), quatAt(qpos, b * nq + j.qposadr));
      for (let k = 0; k < 3; k++) v[j.dofadr + k] = w[k] / dt;
    }
  }
  return qvel;
}

/**
 * Where the reference stands: 'contact' puts the floor where its feet rest,
 * the median of the body's lowest point over the frames in which a foot is
 * slow (a contact); 'lowest' puts it at the clip's single lowest point, so
 * every other frame floats by as much as that one is lower (the rule before
 * 'contact'; a jittery clip is lifted by its deepest outlier).
 */
export const FLOOR_RULES = ['contact', 'lowest'] as const;
export type FloorRule = (typeof FLOOR_RULES)[number];
export const DEFAULT_FLOOR: FloorRule = 'contact';

export const isFloorRule = (v: string): v is FloorRule => (FLOOR_RULES as readonly string[]).includes(v);

/** The floor rule named `v`; an error naming `field` and the rules otherwise. */
export function floorRuleNamed(v: string, field = 'floor'): FloorRule {
  if (!isFloorRule(v)) throw new Error(`${field}: one of ${FLOOR_RULES.join(', ')} expected, got '${v}'`);
  return v;
}

/** Median of the values at the flagged frames; null when none is flagged. */
function medianWhere(values: Float64Array, flags: Uint8Array): number | null {
  const picked = values.filter((_, f) => flags[f] === 1).sort();
  if (picked.length === 0) return null;
  const h = picked.length >> 1;
  return picked.length % 2 ? picked[h] : (picked[h - 1] + picked[h]) / 2;
}

/** World positions (frames × 24 × 3) of the SMPL joints of the character's qpos frames. */
export function qposJoints(qpos: Float64Array, desc: CharacterDescription): Float64Array {
  const frames = qpos.length / desc.nq;
  const qposadr = new Array<number>(SMPL_JOINTS).fill(-1);
  for (const j of desc.joints) qposadr[j.smpl] = j.qposadr;
  const joints = new Float64Array(frames * SMPL_JOINTS * 3);
  for (let f = 0; f < frames; f++) fkQpos(qpos, f * desc.nq, qposadr, joints.subarray(f * SMPL_JOINTS * 3, (f + 1) * SMPL_JOINTS * 3));
  return joints;
}

/** How far above the clip's lowest point (m) a frame with a slow foot still counts as standing for the floor rule. */
export const CONTACT_BAND = 0.15;

/**
 * Lowers `qpos` (already on its lowest point) in place so that the median
 * clearance over its contact frames (a slow foot, the body within
 * CONTACT_BAND of the lowest point) is 0; returns the height added (≤ 0).
 * No contact frame (every foot always moving): nothing changes.
 */
function restOnContacts(sim: Sim, qpos: Float64Array, desc: CharacterDescription, sdf?: SceneSdf | null): number {
  const { nq } = desc;
  const frames = qpos.length / nq;
  if (frames < 2) return 0;
  const clearance = clearances(sim, qpos, nq, sdf);
  // a slow foot high above the lowest point is not standing (the apex of a jump, a clip held in the air)
  const contact = footContacts({ fps: FRAME_RATE, frames, joints: qposJoints(qpos, desc) }).map((c, f) => (c && clearance[f] < CONTACT_BAND ? 1 : 0));
  const median = medianWhere(clearance, contact);
  if (median === null) return 0;
  for (let o = 2; o < qpos.length; o += nq) qpos[o] -= median;
  return -median;
}

/**
 * Builds the reference. `sim` (a simulation of the same character) is used
 * to put the clip on z = 0, or with `sdf` (docs/scenes.md) on the scene, by
 * the floor rule (FloorRule).
 */
export function makeReference(motion: ReferenceMotion, character: Character, sim: Sim, sdf?: SceneSdf | null, floor: FloorRule = DEFAULT_FLOOR): TrackingReference {
  const m30 = at30Hz(motion);
  const desc = character.description;
  const { nq, nv } = desc;
  const frames = m30.frames;
  const pelvisRest: [number, number, number] = [character.restJoints[0], character.restJoints[1], character.restJoints[2]];
  const qpos = new Float64Array(frames * nq);
  for (let f = 0; f < frames; f++) poseToQpos(desc, pelvisRest, m30.poses, 72 * f, m30.trans, 3 * f, 0, qpos, f * nq);

  // Ground: the lowest point of the body's geometry over the whole clip, then where the feet rest
  let groundShift = liftOntoGround(sim, qpos, nq, sdf);
  if (floor === 'contact') groundShift += restOnContacts(sim, qpos, desc, sdf);

  const qvel = velocitiesOf(qpos, frames, desc);
  return { frames, nq, nv, qpos, qvel, groundShift, floor, pelvisRest, motion: m30, description: desc };
}

/** PD reference of the 8 control steps from frame t to t+1: 8 × 17 quaternions, slerped. */
export function controlStepTargets(ref: TrackingReference, t: number, out = new Float64Array(STEP_QUATS)): Float64Array {
  const { nq } = ref;
  const joints = ref.description.joints;
  for (let k = 1; k <= CONTROL_STEPS; k++) {
    const a = k / CONTROL_STEPS;
    joints.forEach((j, i) => {
      const q = quatSlerp(quatAt(ref.qpos, t * nq + j.qposadr), quatAt(ref.qpos, (t + 1) * nq + j.qposadr), a);
      out.set(q, ((k - 1) * 17 + i) * 4);
    });
  }
  return out;
}

/** The initial state: reference frame `f` with its velocity (Neural MoCon, Huang et al., CVPR 2022, supplementary Sec. 1.4). */
export function initialState(ref: TrackingReference, f: number, stateSize: number): Float64Array {
  const s = new Float64Array(stateSize);
  s.set(ref.qpos.subarray(f * ref.nq, (f + 1) * ref.nq), 1);
  s.set(ref.qvel.subarray(f * ref.nv, (f + 1) * ref.nv), 1 + ref.nq);
  return s;
}
