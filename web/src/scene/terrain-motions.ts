// Motions onto the scene presets, made from real data in Debian's
// assimp-testmodels (CMU 01_01: two-footed forward jumps of about 1 m; CMU
// 01_03: a walk on flat ground, put onto the box by raising its footfalls):
// the tests and the terrain evaluation use them. Documented in docs/scenes.md.
import { readBvh } from '../motion/bvh-retarget';
import { fkAll, fkPose } from '../motion/fk';
import { LEG, legIk, type Leg } from '../motion/lift-leg';
import { normalizeFacing, resample, trim } from '../motion/process';
import type { Vec3 } from '../motion/rotation';
import { SMPL_REST } from '../motion/skeleton';
import type { ReferenceMotion } from '../motion/types';
import { BOX, STAIRS } from './presets';

/** Frames at 30 Hz of 01_01 with the jumps used here: standing, a jump (take-off 3.40 s, landing 3.95 s), standing. */
export const JUMP_FRAMES = { start: 75, end: 141 };
const TAKE_OFF = 3.45;
const LANDING = 3.95;

function smoothstep(x: number): number {
  const t = Math.min(1, Math.max(0, x));
  return t * t * (3 - 2 * t);
}

/**
 * 01_01 turned to face +x, its pelvis at x = y = 0 at the file's first frame
 * (so the jumps go along +x: feet at x ≈ 0.66 m before the first jump and
 * ≈ 1.66 m after it), and `rise(t)` metres added to the root height.
 */
function jumpsAlongX(bvhText: string, rise: (t: number) => number, frames = JUMP_FRAMES): ReferenceMotion {
  const full = normalizeFacing(resample(readBvh(bvhText, '01_01.bvh'), 30), 0);
  const trans = full.trans.slice();
  const [x0, y0] = [trans[0], trans[1]];
  for (let f = 0; f < full.frames; f++) {
    trans[3 * f] -= x0;
    trans[3 * f + 1] -= y0;
    trans[3 * f + 2] += rise(f / 30);
  }
  return trim({ ...full, trans }, frames.start, frames.end);
}

/** The first jump of 01_01 lands on the box preset: the root rises by the box height (smoothstep) during the flight. */
export function jumpOntoBox(bvhText: string): ReferenceMotion {
  return jumpsAlongX(bvhText, (t) => BOX.height * smoothstep((t - TAKE_OFF) / (LANDING - TAKE_OFF)));
}

/**
 * Two jumps up the stairs preset: the first lands on step 3 (x ≈ 1.66 m,
 * 0.45 m up), the second on the landing (x ≈ 2.7 m, 0.6 m up); the root rises
 * by those heights during each flight (the second jump's flight is 4.9–5.45 s).
 */
export function jumpsUpStairs(bvhText: string): ReferenceMotion {
  const step3 = 3 * STAIRS.rise;
  const landing = STAIRS.steps * STAIRS.rise;
  return jumpsAlongX(
    bvhText,
    (t) => step3 * smoothstep((t - TAKE_OFF) / (LANDING - TAKE_OFF)) + (landing - step3) * smoothstep((t - 4.9) / 0.55),
    { start: JUMP_FRAMES.start, end: 180 },
  );
}

/**
 * Frames at 30 Hz of CMU 01_03 with a walk of four steps on flat ground: from
 * just after the first step begins (the feet jump 27 cm between the file's
 * first two frames) to the stop before the subject climbs.
 */
export const WALK_FRAMES = { start: 2, end: 73 };

/**
 * Where the walk is put: its first frame turned to face `facing` (radians
 * from +x) with the pelvis at `pelvis` (x, y). On the box its first two
 * footfalls are on the ground and the next three on the box, every sole at
 * least 10 cm from the box's edge; on the stairs it crosses them at a slant
 * (as one walks up wide stairs) from step 1: footfalls on steps 1, 2, 3 and
 * twice on the landing, toes at least 2.9 cm before the next riser, heels
 * over a nosing by at most 8 cm (docs/scenes.md, "Motions onto the presets").
 */
export const WALK_PLACE = {
  box: { facing: (5 * Math.PI) / 180, pelvis: [0.05, 0.74] },
  stairs: { facing: (72 * Math.PI) / 180, pelvis: [1.18, -0.708] },
} as const;

/** A foot is planted while its toe-base joint moves slower than this horizontally (m/s) … */
const STANCE_SPEED = 0.6;
/** … within this of its lowest height in the clip (m). */
const STANCE_HEIGHT = 0.05;

/** Share of a swing in which the foot changes level (a trailing foot planted 10 cm before an edge reaches it at about a fifth of its swing). */
const SWING_LEVEL = 0.3;
/** Extra height (m) at mid-swing of a foot that changes level, over the walk's own swing: room over the edge for a foot tracked a little low. */
const SWING_CLEARANCE = 0.05;

/** Height of the terrain (m) at (x, y). */
export type TerrainHeight = (x: number, y: number) => number;
/** Frames [first, last] in which a foot is planted, and the terrain height under it. */
export interface Stance { first: number; last: number; height: number }

/** The terrain under a foot at frame f: the higher of the heights under its ankle and its toe base. */
function terrainUnder(joints: Float64Array, f: number, leg: Leg, terrain: TerrainHeight): number {
  const at = (j: number, a: number): number => joints[(f * 24 + j) * 3 + a];
  return Math.max(terrain(at(leg.ankle, 0), at(leg.ankle, 1)), terrain(at(leg.foot, 0), at(leg.foot, 1)));
}

/** The planted spans of one foot, each with the highest terrain under the foot during the span. */
export function footStances(motion: ReferenceMotion, joints: Float64Array, leg: Leg, terrain: TerrainHeight): Stance[] {
  const at = (f: number, j: number, a: number): number => joints[(f * 24 + j) * 3 + a];
  let low = Infinity;
  for (let f = 0; f < motion.frames; f++) low = Math.min(low, at(f, leg.foot, 2));
  const planted = (f: number): boolean => {
    const a = Math.max(0, f - 1), b = Math.min(motion.frames - 1, f + 1);
    const speed = (Math.hypot(at(b, leg.foot, 0) - at(a, leg.foot, 0), at(b, leg.foot, 1) - at(a, leg.foot, 1)) * motion.fps) / Math.max(1, b - a);
    return speed < STANCE_SPEED && at(f, leg.foot, 2) < low + STANCE_HEIGHT;
  };
  const spans: Stance[] = [];
  let first = -1;
  let height = -Infinity;
  for (let f = 0; f <= motion.frames; f++) {
    if (f < motion.frames && planted(f)) {
      if (first < 0) [first, height] = [f, -Infinity];
      height = Math.max(height, terrainUnder(joints, f, leg, terrain));
    } else if (first >= 0) {
      spans.push({ first, last: f - 1, height });
      first = -1;
    }
  }
  return spans;
}

/**
 * How far a foot is raised at frame f (`foot`), and how far its leg carries
 * the body (`support`): a stance's terrain height while planted; in a swing
 * between two stances the foot reaches a higher level within the first
 * SWING_LEVEL of the swing and leaves one only in the last SWING_LEVEL, on an
 * arc SWING_CLEARANCE higher at mid-swing (so it clears the edge when it was
 * planted near it), while the support changes over the whole swing (the body
 * rises as the other leg pushes it up).
 */
function liftAt(stances: readonly Stance[], f: number): { foot: number; support: number } {
  let k = 0;
  while (k + 1 < stances.length && stances[k + 1].first <= f) k++;
  const a = stances[k];
  const b = stances[k + 1];
  if (f <= a.last || !b) {
    return { foot: a.height, support: a.height };
  }
  const u = (f - a.last) / (b.first - a.last);
  const d = b.height - a.height;
  const foot = d > 0 ? smoothstep(u / SWING_LEVEL) : smoothstep((u - 1 + SWING_LEVEL) / SWING_LEVEL);
  const arc = d === 0 ? 0 : SWING_CLEARANCE * Math.sin(Math.PI * u);
  return { foot: a.height + d * foot + arc, support: a.height + d * smoothstep(u) };
}

/**
 * `motion` (made on flat ground) put onto `terrain`: each planted foot raised
 * to the terrain under it, the pelvis by the lower leg's support, and both
 * legs solved onto their raised ankles (two-bone IK, feet keep their world
 * rotations). Upper body and timing are the motion's own.
 */
export function onTerrain(motion: ReferenceMotion, terrain: TerrainHeight): ReferenceMotion {
  const joints = fkAll(motion);
  const legs = [LEG.left, LEG.right].map((leg) => {
    const stances = footStances(motion, joints, leg, terrain);
    if (stances.length === 0) {
      const side = leg === LEG.left ? 'left' : 'right';
      throw new Error(`terrain motion: the ${side} foot is never planted (expected frames in which its toe base moves slower than ${STANCE_SPEED} m/s within ${100 * STANCE_HEIGHT} cm of its lowest height)`);
    }
    // a foot in the air at the first (last) frame has left (reaches) the terrain under it there
    const end = motion.frames - 1;
    if (stances[0].first > 0) stances.unshift({ first: 0, last: 0, height: terrainUnder(joints, 0, leg, terrain) });
    if (stances[stances.length - 1].last < end) stances.push({ first: end, last: end, height: terrainUnder(joints, end, leg, terrain) });
    return { leg, stances };
  });
  const poses = motion.poses.slice();
  const trans = motion.trans.slice();
  for (let f = 0; f < motion.frames; f++) {
    const lifts = legs.map((l) => liftAt(l.stances, f));
    const body = Math.min(...lifts.map((l) => l.support));
    const { rotations } = fkPose(motion.poses, 72 * f, motion.trans, 3 * f);
    trans[3 * f + 2] += body;
    const pose = poses.subarray(72 * f, 72 * f + 72);
    const t: Vec3 = [trans[3 * f], trans[3 * f + 1], trans[3 * f + 2]];
    legs.forEach(({ leg }, i) => {
      if (lifts[i].foot === body) return; // the leg as it was
      const j = (f * 24 + leg.ankle) * 3;
      legIk(pose, t, leg, [joints[j], joints[j + 1], joints[j + 2] + lifts[i].foot], rotations[leg.ankle]);
    });
  }
  return { ...motion, poses, trans };
}

/** Height of the box preset at (x, y). */
export function boxHeight(x: number, y: number): number {
  return x >= BOX.start && x <= BOX.start + BOX.length && Math.abs(y) <= BOX.halfWidth ? BOX.height : 0;
}

/** Height of the stairs preset at (x, y). */
export function stairsHeight(x: number, y: number): number {
  const end = STAIRS.start + STAIRS.steps * STAIRS.tread + STAIRS.landing;
  if (x < STAIRS.start || x > end || Math.abs(y) > STAIRS.halfWidth) return 0;
  return STAIRS.rise * Math.min(STAIRS.steps, Math.floor((x - STAIRS.start) / STAIRS.tread) + 1);
}

/** 01_03's walk (WALK_FRAMES) placed by `place`, on flat ground as the file has it. */
export function placedWalk(bvhText: string, place: (typeof WALK_PLACE)['box' | 'stairs']): ReferenceMotion {
  const walk = normalizeFacing(trim(resample(readBvh(bvhText, '01_03.bvh'), 30), WALK_FRAMES.start, WALK_FRAMES.end), place.facing);
  const trans = walk.trans.slice();
  const pelvis = SMPL_REST[0];
  const [dx, dy] = [place.pelvis[0] - trans[0] - pelvis[0], place.pelvis[1] - trans[1] - pelvis[1]];
  for (let f = 0; f < walk.frames; f++) {
    trans[3 * f] += dx;
    trans[3 * f + 1] += dy;
  }
  return { ...walk, trans };
}

/** 01_03's walk with its last three footfalls on the box preset. */
export function walkOntoBox(bvhText: string): ReferenceMotion {
  return onTerrain(placedWalk(bvhText, WALK_PLACE.box), boxHeight);
}

/** 01_03's walk up the stairs preset, from step 1 to the landing. */
export function walkUpStairs(bvhText: string): ReferenceMotion {
  return onTerrain(placedWalk(bvhText, WALK_PLACE.stairs), stairsHeight);
}
