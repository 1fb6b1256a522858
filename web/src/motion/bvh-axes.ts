// Which way is up in a BVH file, from what its animation does: over all
// frames, the axis along which the head stands above the feet. Rest offsets
// alone do not tell it: rigs are built lying along any axis, and their rest
// poses need not be upright T-poses. The rest pose still gives the body's
// own length (units) and, when it has one, a sideways axis (facing).
import { MotionFormatError } from './errors';
import { dot, norm, sub, type Vec3 } from './rotation';
import type { Axis } from './types';

export const AXIS_NAMES: readonly Axis[] = ['x', 'y', 'z', '-x', '-y', '-z'];

export const AXIS_VECTORS: Record<Axis, Vec3> = {
  x: [1, 0, 0], y: [0, 1, 0], z: [0, 0, 1], '-x': [-1, 0, 0], '-y': [0, -1, 0], '-z': [0, 0, -1],
};

/** How the up axis is decided: from the motion (the default) or, as links made before did, from the rest pose. */
export type UpRule = 'motion' | 'rest';

/** The head counts as above the feet along an axis when the feet → head line is within this angle of it. */
const ABOVE_DEG = 60;
/** The winning axis needs the head above the feet in this share of frames … */
const MIN_SHARE = 0.5;
/** … and this much more often than along any other axis. */
const MIN_LEAD = 0.25;

export interface UpDetection { up: Axis; reason: string }

/** The signed axis nearest to v (ignoring the line of `exclude`). */
export function snapAxis(v: Vec3, exclude?: Axis): Axis {
  let best: Axis = 'y';
  let bestDot = -Infinity;
  for (const name of AXIS_NAMES) {
    if (exclude && name.replace('-', '') === exclude.replace('-', '')) continue;
    const d = dot(AXIS_VECTORS[name], v);
    if (d > bestDot) { bestDot = d; best = name; }
  }
  return best;
}

const pct = (share: number): string => `${Math.floor(share * 100)} %`;

/**
 * The up axis of a motion from its head and feet positions per frame (any
 * units, the file's axes). Throws a MotionFormatError naming `--bvh-up` when
 * no axis stands out.
 */
export function upFromMotion(file: string, head: readonly Vec3[], feet: readonly Vec3[]): UpDetection {
  const cosAbove = Math.cos((ABOVE_DEG * Math.PI) / 180);
  const counts = new Map<Axis, number>(AXIS_NAMES.map((a) => [a, 0]));
  let frames = 0;
  for (let f = 0; f < head.length; f++) {
    const d = sub(head[f], feet[f]);
    const n = norm(d);
    if (!(n > 0)) continue;
    frames++;
    for (const a of AXIS_NAMES) if (dot(AXIS_VECTORS[a], d) > cosAbove * n) counts.set(a, counts.get(a)! + 1);
  }
  const ranked = AXIS_NAMES.map((a) => ({ a, share: frames ? counts.get(a)! / frames : 0 })).sort((x, y) => y.share - x.share);
  const [best, second] = ranked;
  if (best.share < MIN_SHARE || best.share - second.share < MIN_LEAD) {
    const seen = ranked.filter((r) => r.share > 0).map((r) => `${r.a} ${pct(r.share)}`).join(', ') || 'no frame';
    throw new MotionFormatError(file, 'up axis', 'a motion whose head stands above its feet along one axis in most frames',
      `head above the feet: ${seen}; pass the up axis: --bvh-up ${AXIS_NAMES.join('|')} (the app: the BVH up axis field)`);
  }
  return { up: best.a, reason: `the head is above the feet in ${pct(best.share)} of frames` };
}

/** The up axis of the rest pose alone (pelvis → head), the rule before motion-based detection. */
export function upFromRest(pelvis: Vec3, top: Vec3 | null): UpDetection {
  if (!top || !(norm(sub(top, pelvis)) > 0)) return { up: 'y', reason: 'no head in the rest pose: y assumed' };
  return { up: snapAxis(sub(top, pelvis)), reason: 'the rest pose points from the pelvis to the head along it' };
}
