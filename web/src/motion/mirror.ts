// Left–right mirror of an SMPL motion (data augmentation for the prior's
// pseudo ground truth, docs/pseudo-gt.md).
//
// The mirror is the reflection M = diag(−1, 1, 1) across the plane x = 0, in
// the body frame (SMPL: +x is the subject's left) and in the world frame
// alike (the root rotation of the rest pose, +90° about x for z-up data,
// keeps x). A rotation R becomes M R M, whose axis-angle is (x, −y, −z)
// (a rotation's axis is a pseudovector: det(M) · M · axis); left and right
// joints swap. SMPL adds the pelvis rest joint J₀ to `trans` unrotated, so
// the pelvis J₀ + t maps to M (J₀ + t), i.e. tₓ → −tₓ − 2·J₀ₓ. The SMPL
// neutral skeleton is only nearly symmetric (the character built from it is
// exactly symmetric about x = J₀ₓ, docs/character.md), so mirroring twice is
// the identity and the character's FK of the mirror is the mirrored FK.
// Shape coefficients are kept: a body's mirror image has (nearly) the same
// shape.
import { SMPL_NAMES, SMPL_REST } from './skeleton';
import { POSE_WIDTH, SMPL_JOINTS, type ReferenceMotion } from './types';

/** For each SMPL joint the index of its mirror image (left_* ↔ right_*, central joints to themselves). */
export const SMPL_MIRROR: readonly number[] = SMPL_NAMES.map((name) => {
  const other = name.startsWith('left_') ? 'right_' + name.slice(5) : name.startsWith('right_') ? 'left_' + name.slice(6) : name;
  const j = SMPL_NAMES.indexOf(other);
  if (j < 0) throw new Error(`SMPL skeleton: joint ${name} has no mirror joint ${other}`);
  return j;
});

/** Mirrors one pose (72 axis-angle values) from `src` at sOff into `dst` at dOff (they must not overlap). */
export function mirrorPose(src: ArrayLike<number>, sOff: number, dst: { [i: number]: number }, dOff: number): void {
  for (let j = 0; j < SMPL_JOINTS; j++) {
    const s = sOff + 3 * SMPL_MIRROR[j];
    const d = dOff + 3 * j;
    dst[d] = src[s];
    dst[d + 1] = -src[s + 1];
    dst[d + 2] = -src[s + 2];
  }
}

/**
 * The left–right mirror of a motion. `pelvisX` is the x of the pelvis rest
 * joint that the motion's `trans` is relative to (SMPL's neutral skeleton,
 * which the default character is built from, by default).
 */
export function mirrorMotion(motion: ReferenceMotion, pelvisX: number = SMPL_REST[0][0]): ReferenceMotion {
  const { frames } = motion;
  const poses = new Float64Array(frames * POSE_WIDTH);
  const trans = new Float64Array(frames * 3);
  for (let f = 0; f < frames; f++) {
    mirrorPose(motion.poses, f * POSE_WIDTH, poses, f * POSE_WIDTH);
    trans[3 * f] = -motion.trans[3 * f] - 2 * pelvisX;
    trans[3 * f + 1] = motion.trans[3 * f + 1];
    trans[3 * f + 2] = motion.trans[3 * f + 2];
  }
  return {
    ...motion,
    poses,
    trans,
    ...(motion.betas ? { betas: motion.betas.slice() } : {}),
    // MotionMeta has no mirror step; callers that need it record it (pseudo-gt's `mirror` array)
    meta: { ...motion.meta, steps: [...motion.meta.steps] },
  };
}
