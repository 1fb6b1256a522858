// The lift-leg reference of the seed's Table 5 (Sec. 2), made by the project:
// one real standing frame of the demo data (both feet on the ground) held
// still, then keyframes: shift the weight onto the right foot, raise the left
// leg (hip and knee flexion), hold it, lower it, shift back, stand. Between
// keyframes the weights ease with smootherstep (C2: no velocity or
// acceleration jumps at the keyframes). The weight shift leans the whole
// body about the right ankle until the pelvis is above the middle of the
// right foot, and turns the right ankle back, so the right foot does not move
// at all (docs/eval.md, "Lift leg").
import { demoMotion } from './demo';
import { fkPose } from './fk';
import { quatBetween, quatConj, quatFromAxisAngleAt, quatFromAxisAngleParts, quatMul, quatRotate, quatSlerp, writeAxisAngleAt, type Quat, type Vec3 } from './rotation';
import type { ReferenceMotion } from './types';

/** SMPL joints of the two legs. */
export const LEG = {
  left: { hip: 1, knee: 4, ankle: 7, foot: 10 },
  right: { hip: 2, knee: 5, ankle: 8, foot: 11 },
} as const;

export interface LiftLegKeyframe {
  /** seconds */
  t: number;
  /** 0: as in the standing frame, 1: pelvis above the middle of the standing foot */
  shift: number;
  /** 0: leg down, 1: hipFlexion and kneeFlexion */
  lift: number;
}

export interface LiftLegSpec {
  /** frame of demoMotion (30 Hz) the pose is taken from */
  demoFrame: number;
  /** the leg that is raised; the other one stands */
  lifted: 'left' | 'right';
  /** radians, about the pelvis's lateral (x) axis */
  hipFlexion: number;
  /** radians, about the thigh's lateral (x) axis */
  kneeFlexion: number;
  fps: number;
  keyframes: readonly LiftLegKeyframe[];
}

/**
 * Demo frame 432 (Boxing_Toes.bvh source frame 1640): both feet flat and
 * still (toe joints 3.2 and 1.1 cm up, every foot joint slower than 4 cm/s),
 * feet 46 cm apart. 4 s at 30 Hz (121 frames).
 */
export const LIFT_LEG: LiftLegSpec = {
  demoFrame: 432,
  lifted: 'left',
  hipFlexion: (60 * Math.PI) / 180,
  kneeFlexion: (70 * Math.PI) / 180,
  fps: 30,
  keyframes: [
    { t: 0, shift: 0, lift: 0 },    // stand
    { t: 0.2, shift: 0, lift: 0 },  // weight onto the right foot
    { t: 1.1, shift: 1, lift: 0 },  // raise the left leg
    { t: 1.9, shift: 1, lift: 1 },  // hold
    { t: 2.3, shift: 1, lift: 1 },  // lower
    { t: 3.1, shift: 1, lift: 0 },  // weight back onto both feet
    { t: 3.9, shift: 0, lift: 0 },  // stand
    { t: 4, shift: 0, lift: 0 },
  ],
};

const smootherstep = (x: number): number => x * x * x * (x * (6 * x - 15) + 10);

/** Shift and lift weights at time t (s): smootherstep between the keyframes, held outside them. */
export function keyframeWeights(keys: readonly LiftLegKeyframe[], t: number): { shift: number; lift: number } {
  if (keys.length === 0) throw new Error('lift leg: no keyframes');
  let i = 0;
  while (i + 1 < keys.length && keys[i + 1].t <= t) i++;
  const a = keys[i];
  const b = keys[Math.min(i + 1, keys.length - 1)];
  if (b.t <= a.t || t <= a.t) return { shift: a.shift, lift: a.lift };
  const s = smootherstep(Math.min(1, (t - a.t) / (b.t - a.t)));
  return { shift: a.shift + s * (b.shift - a.shift), lift: a.lift + s * (b.lift - a.lift) };
}

/**
 * The lift-leg motion from one frame of `demo` (a 30 Hz motion): frames
 * 0 … fps × the last keyframe's time.
 */
export function liftLegMotion(demo: ReferenceMotion, spec: LiftLegSpec = LIFT_LEG): ReferenceMotion {
  const f0 = spec.demoFrame;
  if (!(Number.isInteger(f0) && f0 >= 0 && f0 < demo.frames)) throw new Error(`lift leg: frame ${f0} is not in the ${demo.frames}-frame motion`);
  const keys = spec.keyframes;
  for (let i = 1; i < keys.length; i++) if (!(keys[i].t > keys[i - 1].t)) throw new Error('lift leg: keyframe times must increase');
  const lifted = LEG[spec.lifted];
  const stand = LEG[spec.lifted === 'left' ? 'right' : 'left'];
  const pose0 = demo.poses.slice(72 * f0, 72 * f0 + 72);
  const trans0 = demo.trans.slice(3 * f0, 3 * f0 + 3);
  const fk0 = fkPose(pose0, 0, trans0, 0);
  const p = (j: number): Vec3 => [fk0.positions[3 * j], fk0.positions[3 * j + 1], fk0.positions[3 * j + 2]];

  // the full weight shift: a rotation about the standing ankle P that brings
  // the pelvis above the middle S of the standing foot (ankle to foot joint)
  const P = p(stand.ankle);
  const pelvis = p(0);
  const foot = p(stand.foot);
  const S: Vec3 = [(P[0] + foot[0]) / 2, (P[1] + foot[1]) / 2, 0];
  const v: Vec3 = [pelvis[0] - P[0], pelvis[1] - P[1], pelvis[2] - P[2]];
  const reach = Math.hypot(v[0], v[1], v[2]);
  const dx = S[0] - P[0];
  const dy = S[1] - P[1];
  const lean = quatBetween(v, [dx, dy, Math.sqrt(Math.max(0, reach * reach - dx * dx - dy * dy))]);

  const frames = Math.round(keys[keys.length - 1].t * spec.fps) + 1;
  const poses = new Float64Array(72 * frames);
  const trans = new Float64Array(3 * frames);
  const standingKnee = fk0.rotations[stand.knee];
  const standingAnkle = fk0.rotations[stand.ankle];
  for (let f = 0; f < frames; f++) {
    const w = keyframeWeights(keys, f / spec.fps);
    const pose = pose0.slice();
    const A = quatSlerp([1, 0, 0, 0], lean, w.shift);
    // root: rotate the pelvis (position and orientation) about P
    writeAxisAngleAt(quatMul(A, quatFromAxisAngleAt(pose0, 0)), pose, 0);
    const r = rotateAbout(A, pelvis, P);
    for (let a = 0; a < 3; a++) trans[3 * f + a] = trans0[a] + r[a] - pelvis[a];
    // standing ankle: the knee turned with A, so turn the ankle back: the foot keeps its world rotation
    const knee = quatMul(A, standingKnee);
    writeAxisAngleAt(quatMul(quatConj(knee), standingAnkle), pose, 3 * stand.ankle);
    // lifted leg: hip flexion in the pelvis frame (negative about x lifts the thigh forward), knee flexion in the thigh frame
    const hip = quatFromAxisAngleParts([1, 0, 0], -w.lift * spec.hipFlexion);
    writeAxisAngleAt(quatMul(hip, quatFromAxisAngleAt(pose0, 3 * lifted.hip)), pose, 3 * lifted.hip);
    const kn = quatFromAxisAngleParts([1, 0, 0], w.lift * spec.kneeFlexion);
    writeAxisAngleAt(quatMul(kn, quatFromAxisAngleAt(pose0, 3 * lifted.knee)), pose, 3 * lifted.knee);
    poses.set(pose, 72 * f);
  }
  return {
    fps: spec.fps, frames, trans, poses,
    meta: {
      ...demo.meta,
      source: `lift leg (${demo.meta.source} frame ${f0} + keyframes)`,
      warnings: [...(demo.meta.warnings ?? []), `lift leg: synthetic motion made from frame ${f0} and keyframes (web/src/motion/lift-leg.ts)`],
    },
  };
}

function rotateAbout(q: Quat, x: Vec3, about: Vec3): Vec3 {
  const d = quatRotate(q, [x[0] - about[0], x[1] - about[1], x[2] - about[2]]);
  return [about[0] + d[0], about[1] + d[1], about[2] + d[2]];
}

/** The lift-leg motion from the Boxing_Toes.bvh text. */
export function liftLegFromBvh(bvhText: string): ReferenceMotion {
  return liftLegMotion(demoMotion(bvhText));
}
