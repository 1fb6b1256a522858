// The SMPL 24-joint tree, read from the project's one table of these facts
// (wasm/data/smpl_neutral.json, SMPL body frame: +y up, +x subject's left,
// +z forward, metres).
import table from '../../../wasm/data/smpl_neutral.json';

import type { Vec3 } from './rotation';

export const SMPL_NAMES: readonly string[] = table.names;
export const SMPL_PARENTS: readonly number[] = table.parents;
/** Neutral mean-shape rest joint locations, body frame (y-up). */
export const SMPL_REST: readonly Vec3[] = table.joints.map((j) => [j[0], j[1], j[2]] as Vec3);

/** Children of each SMPL joint, in index order. */
export const SMPL_CHILDREN: readonly number[][] = SMPL_NAMES.map((_, i) =>
  SMPL_PARENTS.flatMap((p, c) => (p === i ? [c] : [])),
);

/** Rest offset of joint j from its parent (the root's own rest location for j = 0). */
export function smplRestOffset(j: number): Vec3 {
  const p = SMPL_PARENTS[j];
  const r = SMPL_REST[j];
  if (p < 0) return [r[0], r[1], r[2]];
  const q = SMPL_REST[p];
  return [r[0] - q[0], r[1] - q[1], r[2] - q[2]];
}

export function smplIndex(name: string): number {
  const i = SMPL_NAMES.indexOf(name);
  if (i < 0) throw new Error(`unknown SMPL joint ${name}`);
  return i;
}
