// Synthetic BVH rigs for the detection suites: the SMPL skeleton built in
// any rest orientation (its rest pose lying along any axis) and any world
// frame, in centimetres, playing a given SMPL motion. The joint rotations are
// conjugated so that every frame's world joint positions are those of the
// motion (rotated by `world`): only the rest offsets and the file's axes change.
import { bvhLocalRotation, type BvhFile } from '../../web/src/motion/bvh';
import { Y_UP_TO_Z_UP } from '../../web/src/motion/bvh-retarget';
import { eulerFromQuat, quatConj, quatFromAxisAngleAt, quatMul, quatRotate, type Quat, type Vec3 } from '../../web/src/motion/rotation';
import { SMPL_CHILDREN, SMPL_NAMES, SMPL_REST, smplRestOffset } from '../../web/src/motion/skeleton';
import type { ReferenceMotion } from '../../web/src/motion/types';

const DEG = 180 / Math.PI;
const CM = 100;

/**
 * BVH text of `motion` on the SMPL skeleton whose rest pose is turned by
 * `rest` (SMPL's rest is upright along +y), in a file world turned by `world`
 * from y-up (identity: the file is y-up).
 */
export function rigBvh(motion: ReferenceMotion, rest: Quat, world: Quat = [1, 0, 0, 0]): string {
  const rows: string[] = ['HIERARCHY'];
  const order: number[] = [];
  const emit = (j: number, depth: number) => {
    order.push(j);
    const off = j === 0 ? [0, 0, 0] : quatRotate(rest, smplRestOffset(j));
    rows.push(`${depth ? 'JOINT' : 'ROOT'} ${SMPL_NAMES[j]}`, '{', `OFFSET ${off.map((v) => (v * CM).toFixed(6)).join(' ')}`,
      `CHANNELS ${depth ? '3' : '6 Xposition Yposition Zposition'} Zrotation Yrotation Xrotation`);
    if (!SMPL_CHILDREN[j].length) {
      const end = quatRotate(rest, SMPL_NAMES[j] === 'head' ? [0, 0.1, 0] : smplRestOffset(j).map((v) => v * 0.5) as Vec3);
      rows.push('End Site', '{', `OFFSET ${end.map((v) => (v * CM).toFixed(6)).join(' ')}`, '}');
    }
    for (const c of SMPL_CHILDREN[j]) emit(c, depth + 1);
    rows.push('}');
  };
  emit(0, 0);
  rows.push('MOTION', `Frames: ${motion.frames}`, `Frame Time: ${(1 / motion.fps).toPrecision(12)}`);
  const toFile = quatMul(world, quatConj(Y_UP_TO_Z_UP));
  const restInv = quatConj(rest);
  const deg = (q: Quat) => eulerFromQuat(q, ['z', 'y', 'x']).map((a) => (a * DEG).toFixed(8));
  for (let f = 0; f < motion.frames; f++) {
    const values: string[] = [];
    for (const j of order) {
      const q = quatFromAxisAngleAt(motion.poses, f * 72 + 3 * j);
      if (j === 0) {
        const pelvis = quatRotate(toFile, [0, 1, 2].map((i) => motion.trans[3 * f + i] + SMPL_REST[0][i]) as Vec3);
        values.push(...pelvis.map((v) => (v * CM).toFixed(6)), ...deg(quatMul(quatMul(toFile, q), restInv)));
      } else {
        values.push(...deg(quatMul(quatMul(rest, q), restInv)));
      }
    }
    rows.push(values.join(' '));
  }
  return rows.join('\n') + '\n';
}

/**
 * A parsed BVH with its rest pose turned by `rest` and its first `frames`
 * frames re-expressed so that every joint's world position stays as it was:
 * offsets (and end sites) turned, each joint's rotation conjugated
 * (Q·L·Q⁻¹; the root's L·Q⁻¹), written back in its own channel order.
 * Joints need three rotation channels and no position channels but the root's.
 */
export function rotateRest(bvh: BvhFile, rest: Quat, frames = bvh.frames): BvhFile {
  const inv = quatConj(rest);
  const cpf = bvh.channelsPerFrame;
  const data = bvh.data.slice(0, frames * cpf);
  const joints = bvh.joints.map((j) => {
    if (j.rotationOrder.length !== 3 || (j.parent >= 0 && j.positionSlots.some((s) => s >= 0))) {
      throw new Error(`rotateRest: joint ${j.name} needs three rotation channels and no position channels`);
    }
    return {
      ...j,
      offset: j.parent < 0 ? j.offset : quatRotate(rest, j.offset),
      ...(j.endSite ? { endSite: quatRotate(rest, j.endSite) } : {}),
    };
  });
  for (let f = 0; f < frames; f++) {
    bvh.joints.forEach((j, k) => {
      const q = bvhLocalRotation(bvh, k, f);
      const turned = j.parent < 0 ? quatMul(q, inv) : quatMul(quatMul(rest, q), inv);
      eulerFromQuat(turned, j.rotationOrder).forEach((a, i) => { data[f * cpf + j.rotationSlots[i]] = a * DEG; });
    });
  }
  return { ...bvh, joints, frames, data };
}
