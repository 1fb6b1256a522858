// SMPL forward kinematics: world joint positions of a ReferenceMotion frame.
// G_0 = [R_0, J_0 + trans], G_j = G_parent · [R_j, J_j − J_parent]; the joint
// position is the translation of G_j (SMPL rotates about the joint location,
// so the pelvis sits at trans + J_0 whatever the root rotation).
import { quatFromAxisAngleAt, quatMul, quatRotate, type Quat } from './rotation';
import { SMPL_PARENTS, SMPL_REST, smplRestOffset } from './skeleton';
import { SMPL_JOINTS, type ReferenceMotion } from './types';

const OFFSETS = SMPL_REST.map((_, j) => smplRestOffset(j));

export interface FkResult {
  positions: Float64Array;  // 24×3 world positions
  rotations: Quat[];        // 24 world (global) rotations
}

/**
 * FK from each joint's local rotation (`local(j)`) with the pelvis at
 * `pelvis`: the one chain both pose forms below use.
 */
function fkChain(local: (j: number) => Quat, pelvis: ArrayLike<number>, pelvisOffset: number, out: Float64Array): Quat[] {
  const rotations: Quat[] = new Array(SMPL_JOINTS);
  for (let j = 0; j < SMPL_JOINTS; j++) {
    const p = SMPL_PARENTS[j];
    if (p < 0) {
      rotations[j] = local(j);
      for (let k = 0; k < 3; k++) out[k] = pelvis[pelvisOffset + k];
      continue;
    }
    rotations[j] = quatMul(rotations[p], local(j));
    const d = quatRotate(rotations[p], OFFSETS[j]);
    out[3 * j] = out[3 * p] + d[0];
    out[3 * j + 1] = out[3 * p + 1] + d[1];
    out[3 * j + 2] = out[3 * p + 2] + d[2];
  }
  return rotations;
}

/** FK of one pose: `poses[poseOffset..+72]` axis-angle, `trans[transOffset..+3]`. */
export function fkPose(
  poses: ArrayLike<number>, poseOffset: number,
  trans: ArrayLike<number>, transOffset: number,
  out: Float64Array = new Float64Array(SMPL_JOINTS * 3),
): FkResult {
  const pelvis = [OFFSETS[0][0] + trans[transOffset], OFFSETS[0][1] + trans[transOffset + 1], OFFSETS[0][2] + trans[transOffset + 2]];
  const rotations = fkChain((j) => quatFromAxisAngleAt(poses, poseOffset + 3 * j), pelvis, 0, out);
  return { positions: out, rotations };
}

const IDENTITY: Quat = [1, 0, 0, 0];

/**
 * World joint positions (24×3) of a character's qpos at `offset`: the root
 * position is the pelvis, its quaternion the global orientation, and
 * `qposadr[j]` the address of SMPL joint j's quaternion (-1: a joint the
 * character does not move, at rest). No axis-angle round trip, so the
 * tracker can test many states per frame.
 */
export function fkQpos(qpos: ArrayLike<number>, offset: number, qposadr: readonly number[], out: Float64Array = new Float64Array(SMPL_JOINTS * 3)): Float64Array {
  const local = (j: number): Quat => {
    const a = j === 0 ? 3 : qposadr[j];
    return a < 0 ? IDENTITY : [qpos[offset + a], qpos[offset + a + 1], qpos[offset + a + 2], qpos[offset + a + 3]];
  };
  fkChain(local, qpos, offset, out);
  return out;
}

/** World positions (24×3) of the joints of `motion` at `frame`. */
export function fk(motion: ReferenceMotion, frame: number, out?: Float64Array): Float64Array {
  return fkPose(motion.poses, frame * 72, motion.trans, frame * 3, out).positions;
}

/** World positions of every frame: frames×24×3. */
export function fkAll(motion: ReferenceMotion): Float64Array {
  const out = new Float64Array(motion.frames * SMPL_JOINTS * 3);
  for (let f = 0; f < motion.frames; f++) fk(motion, f, out.subarray(f * 72, f * 72 + 72));
  return out;
}
