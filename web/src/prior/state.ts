// The prior's 114-D character state (Neural MoCon, Huang et al., CVPR 2022, supplementary Sec. 1) from the
// simulator's qpos/qvel, and the noisy start states of the pseudo ground
// truth (docs/pseudo-gt.md).
//
// Layout, joints in the order of the character description (the order of the
// 51-D target pose):
//   [0, 3)     root translation (world, z-up, m)
//   [3, 6)     root rotation, axis-angle (body → world)
//   [6, 57)    17 ball joints, axis-angle (local to the parent)
//   [57, 60)   root linear velocity (world frame, m/s)
//   [60, 63)   root angular velocity (body frame, rad/s; MuJoCo's free joint)
//   [63, 114)  17 joint angular velocities (joint frame, rad/s)
import type { CharacterDescription } from '../engine/core';
import { axisAngleFromQuat, quatFromAxisAngle, quatMul, quatNormalize, type Quat } from '../motion/rotation';
import type { TrackingReference } from '../tracking/reference';

export const STATE_DIM = 114;

/** Writes the 114-D state of (qpos, qvel) into out[oOff..oOff+114). */
export function stateVector(
  desc: CharacterDescription, qpos: ArrayLike<number>, qOff: number, qvel: ArrayLike<number>, vOff: number,
  out: Float64Array, oOff = 0,
): void {
  for (let k = 0; k < 3; k++) out[oOff + k] = qpos[qOff + k];
  const root = axisAngleFromQuat(quatAt(qpos, qOff + 3));
  out.set(root, oOff + 3);
  desc.joints.forEach((j, i) => out.set(axisAngleFromQuat(quatAt(qpos, qOff + j.qposadr)), oOff + 6 + 3 * i));
  for (let k = 0; k < 6; k++) out[oOff + 57 + k] = qvel[vOff + k];
  desc.joints.forEach((j, i) => {
    for (let k = 0; k < 3; k++) out[oOff + 63 + 3 * i + k] = qvel[vOff + j.dofadr + k];
  });
}

function quatAt(q: ArrayLike<number>, o: number): Quat {
  return [q[o], q[o + 1], q[o + 2], q[o + 3]];
}

// --- counter-based normal deviates ------------------------------------------------

// 32-bit integer mixing (Math.imul, shifts, xor): exact in every JavaScript
// engine, so a rerun anywhere draws the same numbers.
function mix32(h: number): number {
  h ^= h >>> 16;
  h = Math.imul(h, 0x7feb352d);
  h ^= h >>> 15;
  h = Math.imul(h, 0x846ca68b);
  h ^= h >>> 16;
  return h >>> 0;
}

/** A 32-bit hash of a tuple of 32-bit words (order matters). */
export function hashWords(words: readonly number[]): number {
  let h = 0x243f6a88;
  for (const w of words) h = mix32((h ^ mix32(w >>> 0)) + 0x9e3779b9);
  return h;
}

/** Uniform in [0, 1) with 53 bits from two hashes of (key…, counter). */
function uniform(key: readonly number[], counter: number): number {
  const hi = hashWords([...key, counter, 0]) >>> 5; // 27 bits
  const lo = hashWords([...key, counter, 1]) >>> 6; // 26 bits
  return (hi * 67108864 + lo) / 9007199254740992;
}

/**
 * Standard normal deviate number `dim` of `key`: the sum of 12 uniforms minus
 * 6 (mean 0, variance 1, tails cut at ±6), as the C++ sampler draws them;
 * only + and × on doubles, so it is the same in every engine.
 */
export function normal(key: readonly number[], dim: number): number {
  let s = 0;
  for (let i = 0; i < 12; i++) s += uniform(key, 12 * dim + i);
  return s - 6;
}

// --- noisy start states ---------------------------------------------------------------

/** Standard deviations of the start-state noise (the paper's Sec. 1.3: "random noises in the character state"). */
export const START_NOISE = {
  /** m, root x and y; the height is left as in the data (no extra sinking into, or floating above, the floor) */
  rootPosition: 0.01,
  /** rad, per axis, applied in the body frame: R ← R · exp(n) */
  rootRotation: 0.02,
  /** rad, per axis of each ball joint: q ← q · exp(n) */
  joint: 0.05,
  /** m/s, per axis of the root's linear velocity */
  rootLinearVelocity: 0.1,
  /** rad/s, per axis of the root's and every joint's angular velocity */
  angularVelocity: 0.2,
} as const;

function perturbQuat(q: Quat, key: readonly number[], dim: number, sd: number): Quat {
  const n = quatFromAxisAngle([sd * normal(key, dim), sd * normal(key, dim + 1), sd * normal(key, dim + 2)]);
  return quatNormalize(quatMul(q, n));
}

/**
 * The simulator state ([time, qpos, qvel, act, qacc_warmstart]) at reference
 * frame t (qpos, and qvel by central differences: the data's own state by
 * linear interpolation of its neighbours) plus START_NOISE × scale, drawn
 * from `key` (seed, clip, mirror, frame) so a rerun gets the same state.
 */
export function noisyStartState(ref: TrackingReference, t: number, stateSize: number, key: readonly number[], scale: number): Float64Array {
  const { nq, nv } = ref;
  const s = new Float64Array(stateSize);
  const q = s.subarray(1, 1 + nq);
  const v = s.subarray(1 + nq, 1 + nq + nv);
  q.set(ref.qpos.subarray(t * nq, (t + 1) * nq));
  v.set(ref.qvel.subarray(t * nv, (t + 1) * nv));
  if (scale === 0) return s;
  // deviates 0–1 root position, 2–4 root rotation, 5–7 root linear velocity,
  // 8–10 root angular velocity, then per joint i: 11 + 6i rotation, 14 + 6i velocity
  const N = START_NOISE;
  q[0] += scale * N.rootPosition * normal(key, 0);
  q[1] += scale * N.rootPosition * normal(key, 1);
  q.set(perturbQuat(quatAt(q, 3), key, 2, scale * N.rootRotation), 3);
  for (let k = 0; k < 3; k++) v[k] += scale * N.rootLinearVelocity * normal(key, 5 + k);
  for (let k = 0; k < 3; k++) v[3 + k] += scale * N.angularVelocity * normal(key, 8 + k);
  ref.description.joints.forEach((j, i) => {
    q.set(perturbQuat(quatAt(q, j.qposadr), key, 11 + 6 * i, scale * N.joint), j.qposadr);
    for (let k = 0; k < 3; k++) v[j.dofadr + k] += scale * N.angularVelocity * normal(key, 14 + 6 * i + k);
  });
  return s;
}
