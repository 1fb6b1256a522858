// What a user is told about a motion once it is read: how it was read (up
// axis, units, calibration frames, tolerated irregularities) as notes, and a
// plausibility check whose failures are warnings with the likely fix. A
// reference read with the wrong up axis or units stands on its head, floats
// metres above the floor or spans a stadium; the user must hear about it,
// not find the ghost off-screen.
import { upFromMotion, type UpDetection } from './bvh-axes';
import { calibrationNote } from './calibration';
import { fkAll } from './fk';
import type { Vec3 } from './rotation';
import { smplIndex } from './skeleton';
import { smoothNote } from './smooth';
import type { Axis, LengthUnit, ReferenceMotion } from './types';

/** Limits of the check (a person, read right, stays well inside them). */
export const PLAUSIBLE = {
  /** pelvis height range over the clip, m */
  rootRange: 2,
  /** share of frames with the head below the pelvis */
  headDown: 0.5,
  /** share of frames with the pelvis → head line within `levelDeg` of level */
  lying: 0.5,
  levelDeg: 30,
  /** a foot this far (m) above the clip's floor … */
  footAbove: 0.5,
  /** … in this share of frames */
  footShare: 0.5,
  /** BVH body scale (SMPL size / source size) outside [1/x, x] */
  bodyScale: 2,
} as const;

/** The options that fix a misread file, CLI and app. */
export const FIX = {
  up: '--bvh-up x|y|z|-x|-y|-z (the app: BVH up axis)',
  units: '--units m|cm|mm|inch|cmu (the app: BVH units)',
  world: 'a file that is not z-up: mocon convert IN OUT --up AXIS',
} as const;

const pct = (share: number): string => `${Math.round(share * 100)} %`;

/** How the motion was read, one line each (the CLI prints them, the app shows them under a details line). */
export function motionNotes(m: ReferenceMotion): string[] {
  const r = m.meta.retarget;
  const notes: string[] = [];
  if (r) {
    notes.push(`up ${r.upAxis}: ${r.upReason}`);
    notes.push(`units ${r.units}: ${r.unitsReason}`);
    const c = r.contacts;
    const mm = (v: number | null) => (v === null ? '–' : v.toFixed(0));
    if (c) notes.push(`contacts kept: a foot planted in ${c.frames} of ${m.meta.sourceFrames} frames; sliding on them ${mm(c.slidingSourceMmPerS)} mm/s in the source, ${mm(c.slidingCopiedMmPerS)} copied, ${mm(c.slidingKeptMmPerS)} kept`);
  }
  const cal = calibrationNote(m);
  if (cal) notes.push(cal);
  const smooth = smoothNote(m);
  if (smooth) notes.push(smooth);
  for (const w of m.meta.warnings ?? []) notes.push(w);
  return notes;
}

/** How a BVH was read, as a link writes it so that opening the link reads it the same way; null for other formats. */
export function readChoice(m: ReferenceMotion): { up: Axis; units: LengthUnit; calibration: 'trim' | 'keep'; contacts?: true } | null {
  const r = m.meta.retarget;
  if (!r) return null;
  return {
    up: r.upAxis, units: r.units, calibration: m.meta.calibration && !m.meta.calibration.kept ? 'trim' : 'keep',
    ...(r.contacts ? { contacts: true as const } : {}),
  };
}

/** The up axis SMPL joint positions (z-up by convention) show, as a BVH's are found (bvh-axes.ts); null when they do not tell. */
function worldUp(pos: Float64Array, frames: number): UpDetection | null {
  const at = (f: number, j: number): Vec3 => [pos[72 * f + 3 * j], pos[72 * f + 3 * j + 1], pos[72 * f + 3 * j + 2]];
  const head: Vec3[] = [], feet: Vec3[] = [];
  const [h, l, r] = ['head', 'left_ankle', 'right_ankle'].map(smplIndex);
  for (let f = 0; f < frames; f++) {
    head.push(at(f, h));
    const a = at(f, l), b = at(f, r);
    feet.push([(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2]);
  }
  try {
    return upFromMotion('', head, feet);
  } catch {
    return null;
  }
}

/** The checks a misread motion fails, each with its likely fix; empty when it looks like a person. */
export function plausibilityWarnings(m: ReferenceMotion): string[] {
  const bvh = m.meta.format === 'bvh';
  const pos = fkAll(m);
  // read against what the motion itself shows: name that axis
  const own = bvh ? m.meta.retarget?.motionUp : worldUp(pos, m.frames);
  const axisFix = !bvh
    ? (own && own.up !== 'z' ? `a file that is not z-up: mocon convert IN OUT --up ${own.up} (in the motion ${own.reason})` : FIX.world)
    : own && own.up !== m.meta.retarget!.upAxis ? `--bvh-up ${own.up} (the app: BVH up axis ${own.up}; in the motion ${own.reason})` : FIX.up;
  const out: string[] = [];
  const pelvis = smplIndex('pelvis'), head = smplIndex('head');
  const feet = ['left_ankle', 'right_ankle', 'left_foot', 'right_foot'].map(smplIndex);
  const level = Math.sin((PLAUSIBLE.levelDeg * Math.PI) / 180);
  let lo = Infinity, hi = -Infinity, floor = Infinity, headDown = 0, lying = 0;
  const lowest = new Float64Array(m.frames);
  for (let f = 0; f < m.frames; f++) {
    const z = (j: number) => pos[72 * f + 3 * j + 2];
    lo = Math.min(lo, z(pelvis)); hi = Math.max(hi, z(pelvis));
    if (z(head) < z(pelvis)) headDown++;
    const d = [0, 1, 2].map((i) => pos[72 * f + 3 * head + i] - pos[72 * f + 3 * pelvis + i]);
    if (Math.abs(d[2]) < level * Math.hypot(d[0], d[1], d[2])) lying++;
    lowest[f] = Math.min(...feet.map(z));
    floor = Math.min(floor, lowest[f]);
  }
  let footUp = 0;
  for (let f = 0; f < m.frames; f++) if (lowest[f] - floor > PLAUSIBLE.footAbove) footUp++;
  const n = Math.max(m.frames, 1);
  if (hi - lo > PLAUSIBLE.rootRange) {
    out.push(`the pelvis height spans ${(hi - lo).toFixed(1)} m (a person's stays within ${PLAUSIBLE.rootRange} m): the up axis or the units are likely wrong; pass ${axisFix}${bvh ? ` or ${FIX.units}` : ''}`);
  }
  if (headDown / n > PLAUSIBLE.headDown) {
    out.push(`the head is below the pelvis in ${pct(headDown / n)} of frames: the up axis is likely wrong; pass ${axisFix}`);
  }
  if (lying / n > PLAUSIBLE.lying && headDown / n <= PLAUSIBLE.headDown) {
    out.push(`the body lies within ${PLAUSIBLE.levelDeg}° of level in ${pct(lying / n)} of frames: the up axis is likely wrong; pass ${axisFix}`);
  }
  if (footUp / n > PLAUSIBLE.footShare) {
    out.push(`the feet are more than ${PLAUSIBLE.footAbove} m above the floor in ${pct(footUp / n)} of frames: the up axis is likely wrong; pass ${axisFix}`);
  }
  const s = m.meta.retarget?.bodyScale;
  if (s !== undefined && (s > PLAUSIBLE.bodyScale || s < 1 / PLAUSIBLE.bodyScale)) {
    out.push(`the body is ${(1 / s).toPrecision(2)} times the size of a person in the file's units (${m.meta.retarget!.units}): the units are likely wrong; pass ${FIX.units}`);
  }
  return out;
}
