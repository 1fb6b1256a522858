// BVH export of the SMPL skeleton: SMPL joint names, y-up, centimetres,
// ZYX rotation channels; reading it back maps joint for joint (preset 'smpl').
import { Y_UP_TO_Z_UP } from './bvh-retarget';
import { eulerFromQuat, quatConj, quatFromAxisAngleAt, quatMul, quatRotate, type Vec3 } from './rotation';
import { SMPL_CHILDREN, SMPL_NAMES, SMPL_REST, smplRestOffset } from './skeleton';
import type { ReferenceMotion } from './types';

const ORDER = ['z', 'y', 'x'] as const;
const DEG = 180 / Math.PI;
const CM = 100;

function num(v: number): string {
  const s = v.toFixed(8);
  return s === '-0.00000000' ? '0.00000000' : s;
}

/** End Site offset of a leaf: its bone continued for half its length (head: 10 cm up). */
function endSite(j: number): Vec3 {
  if (SMPL_NAMES[j] === 'head') return [0, 0.1, 0];
  const o = smplRestOffset(j);
  return [o[0] * 0.5, o[1] * 0.5, o[2] * 0.5];
}

export function writeBvh(motion: ReferenceMotion): string {
  const lines: string[] = ['HIERARCHY'];
  const order: number[] = [];
  const emit = (j: number, depth: number) => {
    const pad = '  '.repeat(depth);
    order.push(j);
    const off = j === 0 ? [0, 0, 0] : smplRestOffset(j);
    lines.push(`${pad}${j === 0 ? 'ROOT' : 'JOINT'} ${SMPL_NAMES[j]}`, `${pad}{`);
    lines.push(`${pad}  OFFSET ${off.map((v) => num(v * CM)).join(' ')}`);
    lines.push(`${pad}  CHANNELS ${j === 0 ? '6 Xposition Yposition Zposition ' : '3 '}Zrotation Yrotation Xrotation`);
    if (SMPL_CHILDREN[j].length === 0) {
      lines.push(`${pad}  End Site`, `${pad}  {`, `${pad}    OFFSET ${endSite(j).map((v) => num(v * CM)).join(' ')}`, `${pad}  }`);
    }
    for (const c of SMPL_CHILDREN[j]) emit(c, depth + 1);
    lines.push(`${pad}}`);
  };
  emit(0, 0);
  lines.push('MOTION', `Frames: ${motion.frames}`, `Frame Time: ${(1 / motion.fps).toPrecision(12)}`);
  const toYUp = quatConj(Y_UP_TO_Z_UP);
  for (let f = 0; f < motion.frames; f++) {
    const values: string[] = [];
    // Pelvis world position (z-up) = trans + J_0; the BVH root is the pelvis, y-up.
    const pelvis = quatRotate(toYUp, [
      motion.trans[3 * f] + SMPL_REST[0][0], motion.trans[3 * f + 1] + SMPL_REST[0][1], motion.trans[3 * f + 2] + SMPL_REST[0][2],
    ]);
    for (const j of order) {
      let q = quatFromAxisAngleAt(motion.poses, f * 72 + 3 * j);
      if (j === 0) {
        q = quatMul(toYUp, q);
        values.push(...pelvis.map((v) => num(v * CM)));
      }
      values.push(...eulerFromQuat(q, ORDER).map((a) => num(a * DEG)));
    }
    lines.push(values.join(' '));
  }
  return lines.join('\n') + '\n';
}
