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

const pct = (share: number): string => `${Math.floor(share * 100)} %`;

export interface UpDetection { up: Axis; reason: string }

/** The floor fallback: the lowest point's spread over the frames (10th to 90th percentile) … */
const FLOOR_SPREAD = 0.15;   // … at most this share of the body's length along the winning line,
const FLOOR_LEAD = 0.5;      // … and at most this share of the next line's (or of the other side's, for the sign)

/**
 * The lowest point of every frame along each signed axis (AXIS_NAMES order;
 * any units, the file's axes): along the real up axis it stays on the floor
 * wherever the body goes, while along the others it follows the body.
 */
export function lowestPoints(frames: readonly (readonly Vec3[])[]): Float64Array[] {
  const lows = AXIS_NAMES.map(() => new Float64Array(frames.length));
  frames.forEach((pts, f) => {
    AXIS_NAMES.forEach((a, k) => {
      let lo = Infinity;
      for (const p of pts) lo = Math.min(lo, dot(AXIS_VECTORS[a], p));
      lows[k][f] = lo;
    });
  });
  return lows;
}

function spread(values: Float64Array): number {
  const s = Float64Array.from(values).sort();
  return s.length ? s[Math.floor(0.9 * (s.length - 1))] - s[Math.floor(0.1 * (s.length - 1))] : Infinity;
}

/**
 * When the head and feet do not tell (a clip spent lying or crawling): the
 * line along which the lowest point stays put (the floor), its side from the
 * lowest point too, or from the rest pose when both sides stay put alike.
 */
function upFromFloor(lows: readonly Float64Array[], size: number, restUp: Axis | null): UpDetection | null {
  const spreads = lows.map(spread);
  const lines = [0, 1, 2].map((i) => ({ i, s: Math.min(spreads[i], spreads[i + 3]) })).sort((a, b) => a.s - b.s);
  const [best, next] = lines;
  if (!(best.s <= FLOOR_SPREAD * size && best.s <= FLOOR_LEAD * next.s)) return null;
  const plus = spreads[best.i], minus = spreads[best.i + 3];
  let up: Axis;
  let how: string;
  if (plus <= FLOOR_LEAD * minus || minus <= FLOOR_LEAD * plus) {
    up = AXIS_NAMES[plus <= minus ? best.i : best.i + 3];
    how = 'the side it lies on';
  } else if (restUp && restUp.replace('-', '') === AXIS_NAMES[best.i]) {
    up = restUp;
    how = 'the side from the rest pose (pelvis → head)';
  } else return null;
  return {
    up,
    reason: `the head and feet do not tell; the lowest point stays on a floor along the ${AXIS_NAMES[best.i]} line ` +
      `(it moves ${pct(best.s / size)} of the body's length over the frames, ${pct(next.s / size)} along the next line), ${how}`,
  };
}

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

/**
 * The up axis of a motion from its head and feet positions per frame (any
 * units, the file's axes); when they do not tell, from where its lowest
 * points lie (`lows`, lowestPoints) and the rest pose's up axis. Throws a
 * MotionFormatError naming `--bvh-up` when no axis stands out.
 */
export function upFromMotion(
  file: string, head: readonly Vec3[], feet: readonly Vec3[], lows: (() => Float64Array[]) | null = null, restUp: Axis | null = null,
): UpDetection {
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
    const lengths = head.map((h, f) => norm(sub(h, feet[f]))).sort((a, b) => a - b);
    const floor = lows ? upFromFloor(lows(), lengths[lengths.length >> 1] ?? 0, restUp) : null;
    if (floor) return floor;
    const seen = ranked.filter((r) => r.share > 0).map((r) => `${r.a} ${pct(r.share)}`).join(', ') || 'no frame';
    throw new MotionFormatError(file, 'up axis', 'a motion whose head stands above its feet along one axis in most frames',
      `head above the feet: ${seen}; pass the up axis: --bvh-up ${AXIS_NAMES.join('|')} (the app: the BVH up axis field)`);
  }
  return { up: best.a, reason: `the head is above the feet in ${pct(best.share)} of frames` };
}

/** The up axis of the rest pose alone (pelvis → head), the rule before motion-based detection. */
export function upFromRest(pelvis: Vec3, top: Vec3): UpDetection {
  if (!(norm(sub(top, pelvis)) > 0)) return { up: 'y', reason: 'the rest pose has its head on its pelvis: y assumed' };
  return { up: snapAxis(sub(top, pelvis)), reason: 'the rest pose points from the pelvis to the head along it' };
}
