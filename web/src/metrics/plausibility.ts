// Physical plausibility of any motion (kinematic input or simulated output).
// Definitions, sources and the choice of thresholds are in docs/metrics.md.
// Floor: the plane z = 0. Distances reported in mm, accelerations in mm/frame².
import {
  checkJointIndices,
  checkMotion,
  checkPerFrame,
  checkPositive,
  max,
  mean,
  MetricsError,
  requireFrames,
  SMPL_FOOT_JOINTS,
  type MetricMotion,
} from './motion';

/**
 * Fallback body-surface offset (m): the height of the lowest SMPL joint
 * (normally a toe-base joint, 10/11) above the sole when the foot is flat.
 * An estimate, not a measurement of the licensed mesh (docs/metrics.md).
 */
export const DEFAULT_SOLE_OFFSET = 0.02;

/** GMD / HumanML3D foot skating: a foot point is low when below 5 cm (in both frames of a step). */
export const SKATING_HEIGHT = 0.05;
/** GMD / HumanML3D foot skating: 2.5 cm per frame at 20 fps = 0.5 m/s horizontal speed. */
export const SKATING_SPEED = 0.5;
/** WHAM-style contact: a foot point moving less than 1 cm per frame at 30 fps (0.3 m/s) is in contact. */
export const CONTACT_SPEED = 0.3;
/** Balance: body points within 3 cm of the floor can carry load (generous for inputs that float a little). */
export const SUPPORT_HEIGHT = 0.03;
/**
 * Balance: a centre of pressure up to 5 cm off the support counts as on it.
 * Simulated motion, balanced by construction, reaches a few cm (soft
 * contacts, impacts seen through 30 Hz differences; docs/metrics.md).
 */
export const BALANCE_TOLERANCE = 0.05;

const MM = 1000;

export interface LowestPointOptions {
  /** per-frame height of the lowest body point (m), e.g. the simulator's lowest geometry point */
  lowest?: ArrayLike<number>;
  /** used only without `lowest`: lowest point = lowest joint − soleOffset (m); default DEFAULT_SOLE_OFFSET */
  soleOffset?: number;
}

/** Per-frame height (m) of the lowest body point: `lowest` if given, else lowest joint z − soleOffset. */
export function lowestPointHeights(m: MetricMotion, opts: LowestPointOptions = {}): Float64Array {
  const J = checkMotion(m, 'motion');
  if (opts.lowest !== undefined) {
    checkPerFrame(opts.lowest, m.frames, 'options.lowest');
    return Float64Array.from(opts.lowest);
  }
  const sole = opts.soleOffset ?? DEFAULT_SOLE_OFFSET;
  checkPositive(sole, 'options.soleOffset', true);
  const h = new Float64Array(m.frames);
  for (let t = 0; t < m.frames; t++) {
    let z = Infinity;
    for (let j = 0; j < J; j++) z = Math.min(z, m.joints[3 * (t * J + j) + 2]);
    h[t] = z - sole;
  }
  return h;
}

export interface Penetration {
  /** mean over all frames of max(0, −h), mm */
  meanMm: number;
  /** max over frames of max(0, −h), mm */
  maxMm: number;
  /** frames with the lowest point below the floor */
  frames: number;
}

/** Floor penetration from per-frame lowest-point heights (m). */
export function floorPenetration(heights: ArrayLike<number>): Penetration {
  checkPerFrame(heights, null, 'heights');
  const depth = Float64Array.from(heights, (h) => Math.max(0, -h) * MM);
  return { meanMm: mean(depth), maxMm: max(depth), frames: depth.filter((d) => d > 0).length };
}

export interface Floating {
  /** mean over contact frames of max(0, h), mm; null when no frame is in contact */
  meanMm: number | null;
  /** max over contact frames of max(0, h), mm; null when no frame is in contact */
  maxMm: number | null;
  /** frames in which a foot should be in contact */
  contactFrames: number;
}

/** Floating: ground distance of the lowest point (m) over the frames where a foot should be in contact. */
export function floating(heights: ArrayLike<number>, contact: ArrayLike<boolean | number>): Floating {
  const T = checkPerFrame(heights, null, 'heights');
  if (contact === null || typeof contact !== 'object' || contact.length !== T) {
    throw new MetricsError('contact', `expected one flag per frame (${T})`);
  }
  const gaps: number[] = [];
  for (let t = 0; t < T; t++) if (contact[t]) gaps.push(Math.max(0, heights[t]) * MM);
  if (gaps.length === 0) return { meanMm: null, maxMm: null, contactFrames: 0 };
  return { meanMm: mean(gaps), maxMm: max(gaps), contactFrames: gaps.length };
}

export interface Balance {
  /** frames that need the floor to carry at least a tenth of the weight (hops excluded) */
  frames: number;
  /** of those, frames whose centre of pressure is more than the tolerance off the support, or that have no support */
  unbalanced: number;
  /** of the unbalanced, frames with no body point near the floor */
  unsupported: number;
  /** unbalanced / frames; null when no frame needs support */
  ratio: number | null;
  /** mean distance of the centre of pressure from the support over the supported frames, mm; null when none */
  meanOutsideMm: number | null;
}

/** Whether a frame's distance off the support (m; NaN: a hop) makes it unbalanced. */
export const isUnbalanced = (outside: number, tolerance = BALANCE_TOLERANCE): boolean => outside > tolerance;

/**
 * Dynamic balance (zero-moment-point test, docs/metrics.md) from the
 * engine's per-frame distance of the needed centre of pressure from the
 * support (m): 0 on it, Infinity when nothing touches the floor, NaN for a
 * hop (the frame is not counted).
 */
export function balance(outside: ArrayLike<number>, tolerance = BALANCE_TOLERANCE): Balance {
  if (outside === null || typeof outside !== 'object' || typeof outside.length !== 'number' || outside.length === 0) {
    throw new MetricsError('balance', 'expected one distance per frame');
  }
  checkPositive(tolerance, 'options.balanceTolerance');
  let frames = 0, unbalanced = 0, unsupported = 0;
  const distances: number[] = [];
  for (let t = 0; t < outside.length; t++) {
    const d = outside[t];
    if (typeof d !== 'number' || d < 0) {
      throw new MetricsError('balance', `frame ${t}: expected a distance >= 0, Infinity or NaN, got ${d}`);
    }
    if (Number.isNaN(d)) continue;
    frames++;
    if (isUnbalanced(d, tolerance)) unbalanced++;
    if (d === Infinity) unsupported++;
    else distances.push(d * MM);
  }
  return {
    frames, unbalanced, unsupported,
    ratio: frames > 0 ? unbalanced / frames : null,
    meanOutsideMm: distances.length > 0 ? mean(distances) : null,
  };
}

/** Checks a motion (>= 2 frames) and its foot joints (default SMPL_FOOT_JOINTS); returns J and the feet. */
function checkFeet(m: MetricMotion, footJoints: readonly number[] | undefined, what: string) {
  const J = checkMotion(m, 'motion');
  requireFrames(m, 'motion', 2, what);
  const feet = footJoints ?? SMPL_FOOT_JOINTS;
  checkJointIndices(feet, J, 'options.footJoints');
  return { J, feet };
}

export interface ContactOptions {
  /** foot joints tested; default SMPL_FOOT_JOINTS (7, 8, 10, 11) */
  footJoints?: readonly number[];
  /** speed below which a foot point is in contact, m/s; default CONTACT_SPEED */
  contactSpeed?: number;
}

/**
 * WHAM-style contact flags, one per frame: 1 when any foot point moves slower
 * than `contactSpeed` (3-D speed by central difference, one-sided at the ends).
 * No height test: a foot hovering still above the floor "should" be in contact.
 */
export function footContacts(m: MetricMotion, opts: ContactOptions = {}): Uint8Array {
  const { J, feet } = checkFeet(m, opts.footJoints, 'foot contact');
  const vmax = opts.contactSpeed ?? CONTACT_SPEED;
  checkPositive(vmax, 'options.contactSpeed');
  const n = 3 * J;
  const T = m.frames;
  const contact = new Uint8Array(T);
  for (let t = 0; t < T; t++) {
    const a = Math.max(0, t - 1);
    const b = Math.min(T - 1, t + 1);
    for (const j of feet) {
      let sq = 0;
      for (let k = 0; k < 3; k++) {
        const d = m.joints[b * n + 3 * j + k] - m.joints[a * n + 3 * j + k];
        sq += d * d;
      }
      if ((Math.sqrt(sq) * m.fps) / (b - a) < vmax) {
        contact[t] = 1;
        break;
      }
    }
  }
  return contact;
}

export interface SkatingOptions {
  /** foot joints tested; default SMPL_FOOT_JOINTS (7, 8, 10, 11) */
  footJoints?: readonly number[];
  /** a foot point is low below this height (m, joint z); default SKATING_HEIGHT */
  height?: number;
  /** sliding above this horizontal speed (m/s); default SKATING_SPEED */
  speed?: number;
}

export interface Skating {
  /** share of frame steps t → t+1 in which some foot point is low in both frames yet moves faster than `speed` */
  ratio: number;
  /** number of such steps */
  skatingSteps: number;
  /** frame steps evaluated (frames − 1) */
  steps: number;
}

/** Foot skating ratio (GMD / HumanML3D evaluation), on foot joint heights and horizontal (xy) speed. */
export function footSkating(m: MetricMotion, opts: SkatingOptions = {}): Skating {
  const { J, feet } = checkFeet(m, opts.footJoints, 'foot skating');
  const hmax = opts.height ?? SKATING_HEIGHT;
  const vmin = opts.speed ?? SKATING_SPEED;
  checkPositive(hmax, 'options.height');
  checkPositive(vmin, 'options.speed');
  const n = 3 * J;
  const x = m.joints;
  let skatingSteps = 0;
  for (let t = 0; t + 1 < m.frames; t++) {
    for (const j of feet) {
      const i = t * n + 3 * j;
      if (x[i + 2] >= hmax || x[i + n + 2] >= hmax) continue;
      const speed = Math.hypot(x[i + n] - x[i], x[i + n + 1] - x[i + 1]) * m.fps;
      if (speed > vmin) {
        skatingSteps++;
        break;
      }
    }
  }
  const steps = m.frames - 1;
  return { ratio: skatingSteps / steps, skatingSteps, steps };
}

/**
 * Jitter (mm/frame²): mean over interior frames and all joints of the
 * acceleration magnitude |x[t−1] − 2·x[t] + x[t+1]|.
 */
export function jitter(m: MetricMotion): number {
  const J = checkMotion(m, 'motion');
  requireFrames(m, 'motion', 3, 'jitter');
  const n = 3 * J;
  const x = m.joints;
  let s = 0;
  for (let t = 1; t + 1 < m.frames; t++) {
    for (let j = 0; j < J; j++) {
      const i = t * n + 3 * j;
      s += Math.hypot(
        x[i - n] - 2 * x[i] + x[i + n],
        x[i - n + 1] - 2 * x[i + 1] + x[i + n + 1],
        x[i - n + 2] - 2 * x[i + 2] + x[i + n + 2],
      );
    }
  }
  return (MM * s) / ((m.frames - 2) * J);
}
