// The lift-leg reference of Table 5 (Sec. 2) of Neural MoCon (Huang et al.,
// CVPR 2022, supplementary), made by the project:
// one real standing frame of the demo data (both feet on the ground) held
// still, then keyframes: shift the weight onto one foot, raise the other leg
// (hip and knee flexion), hold it, lower it, shift back, stand. Between
// keyframes the weights ease with smootherstep (C2: no velocity or
// acceleration jumps at the keyframes).
//
// The weight shift moves the pelvis sideways (its orientation and the upper
// body unchanged) until the character's centre of mass is above the middle
// of the standing foot, both feet staying where they are (two-bone IK on
// each leg); only then does the other foot leave the floor, and while the
// leg rises the pelvis keeps moving so the centre of mass stays above the
// standing foot. A body on one foot with its centre of mass anywhere else falls
// whatever the controller does (docs/eval.md, "Lift leg").
import { demoMotion } from './demo';
import { fkPose } from './fk';
import {
  cross, dot, norm, quatBetween, quatConj, quatFromAxisAngleAt, quatFromAxisAngleParts, quatMul, quatRotate,
  sub, writeAxisAngleAt, type Quat, type Vec3,
} from './rotation';
import type { CentreOfMass, ReferenceMotion } from './types';

/** SMPL joints of the two legs. */
export const LEG = {
  left: { hip: 1, knee: 4, ankle: 7, foot: 10 },
  right: { hip: 2, knee: 5, ankle: 8, foot: 11 },
} as const;

export interface LiftLegKeyframe {
  /** seconds */
  t: number;
  /** 0: as in the standing frame, 1: centre of mass above the middle of the standing foot */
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
 * Demo frame 447 (Boxing_Toes.bvh source frame 1690): both feet flat and
 * still (toe-base joints 3.1 and 2.0 cm up, every foot joint slower than
 * 8 cm/s), ankles 26 cm apart, the weight mostly on the left foot, so the
 * right leg is the one raised. 4 s at 30 Hz (121 frames).
 */
export const LIFT_LEG: LiftLegSpec = {
  demoFrame: 447,
  lifted: 'right',
  hipFlexion: (60 * Math.PI) / 180,
  kneeFlexion: (70 * Math.PI) / 180,
  fps: 30,
  keyframes: [
    { t: 0, shift: 0, lift: 0 },    // stand
    { t: 0.2, shift: 0, lift: 0 },  // weight onto the left foot
    { t: 1.1, shift: 1, lift: 0 },  // raise the right leg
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

/** The SMPL joints of one leg. */
export type Leg = (typeof LEG)['left' | 'right'];

/**
 * Two-bone IK in place on `pose` (at root translation `trans`): hip and knee
 * turn so the ankle is at `ankle`, the ankle so the foot has world rotation
 * `foot`. The knee bends in its current plane; the hip turns by the smallest
 * rotation, so the knee keeps pointing where it did. A target out of reach
 * leaves the leg straight, pointing at it.
 */
export function legIk(pose: Float64Array, trans: Readonly<Vec3>, leg: Leg, ankle: Readonly<Vec3>, foot: Readonly<Quat>): void {
  const { positions: x, rotations: R } = fkPose(pose, 0, trans, 0);
  const at = (j: number): Vec3 => [x[3 * j], x[3 * j + 1], x[3 * j + 2]];
  const H = at(leg.hip);
  const K = at(leg.knee);
  const A = at(leg.ankle);
  const thigh = sub(K, H);
  const shank = sub(A, K);
  const l1 = norm(thigh);
  const l2 = norm(shank);
  const d = Math.min(Math.max(norm(sub(ankle, H)), Math.abs(l1 - l2) + 1e-6), (l1 + l2) * (1 - 1e-9));
  // knee: from the current interior angle to the one that puts the ankle at distance d
  const interior = Math.acos(Math.min(1, Math.max(-1, -dot(thigh, shank) / (l1 * l2))));
  const wanted = Math.acos(Math.min(1, Math.max(-1, (l1 * l1 + l2 * l2 - d * d) / (2 * l1 * l2))));
  let n = cross(thigh, shank);
  if (norm(n) < 1e-9) n = quatRotate(R[leg.hip], [1, 0, 0]); // straight leg: bend about the thigh's lateral axis
  const bend = quatFromAxisAngleParts(n, interior - wanted);
  const knee = quatMul(bend, R[leg.knee]);
  const A1 = quatRotate(bend, shank);
  // hip: the smallest turn that points hip → ankle at the target
  const turn = quatBetween([thigh[0] + A1[0], thigh[1] + A1[1], thigh[2] + A1[2]], sub(ankle, H));
  const hip = quatMul(turn, R[leg.hip]);
  const kneeWorld = quatMul(turn, knee);
  writeAxisAngleAt(quatMul(quatConj(R[0]), hip), pose, 3 * leg.hip);
  writeAxisAngleAt(quatMul(quatConj(hip), kneeWorld), pose, 3 * leg.knee);
  writeAxisAngleAt(quatMul(quatConj(kneeWorld), foot), pose, 3 * leg.ankle);
}

/** How straight the planted leg may get: hip–ankle distance over thigh + shank (a knee bent about 28°). */
const REACH = 0.97;

/** Fixed-point iterations of the pelvis position per frame: the pelvis moves by the centre of mass's error (to 0.1 mm in 8). */
const BALANCE_ITERATIONS = 8;

/**
 * The lift-leg motion from one frame of `demo` (a 30 Hz motion): frames
 * 0 … fps × the last keyframe's time. `com` is the tracking character's
 * centre of mass.
 */
export function liftLegMotion(demo: ReferenceMotion, com: CentreOfMass, spec: LiftLegSpec = LIFT_LEG): ReferenceMotion {
  const f0 = spec.demoFrame;
  if (!(Number.isInteger(f0) && f0 >= 0 && f0 < demo.frames)) throw new Error(`lift leg: frame ${f0} is not in the ${demo.frames}-frame motion`);
  const keys = spec.keyframes;
  for (let i = 1; i < keys.length; i++) if (!(keys[i].t > keys[i - 1].t)) throw new Error('lift leg: keyframe times must increase');
  const lifted = LEG[spec.lifted];
  const stand = LEG[spec.lifted === 'left' ? 'right' : 'left'];
  const pose0 = Float64Array.from(demo.poses.subarray(72 * f0, 72 * f0 + 72));
  const trans0: Vec3 = [demo.trans[3 * f0], demo.trans[3 * f0 + 1], demo.trans[3 * f0 + 2]];
  const fk0 = fkPose(pose0, 0, trans0, 0);
  const p = (j: number): Vec3 => [fk0.positions[3 * j], fk0.positions[3 * j + 1], fk0.positions[3 * j + 2]];
  // where the feet stay: both ankles, with their world rotations
  const feet = [stand, lifted].map((leg) => ({ leg, ankle: p(leg.ankle), foot: fk0.rotations[leg.ankle] }));
  // the planted lifted leg may straighten to REACH of its length (then the pelvis goes down)
  const reach = Math.max(norm(sub(p(lifted.ankle), p(lifted.hip))),
    REACH * (norm(sub(p(lifted.knee), p(lifted.hip))) + norm(sub(p(lifted.ankle), p(lifted.knee)))));
  const com0 = com(pose0, trans0);
  // the middle of the standing foot (ankle to toe-base joint), horizontally
  const S = [0, 1].map((a) => (p(stand.ankle)[a] + p(stand.foot)[a]) / 2);
  const hipFlex = (w: number): Quat => quatFromAxisAngleParts([1, 0, 0], -w * spec.hipFlexion); // negative about x lifts the thigh forward
  const kneeFlex = (w: number): Quat => quatFromAxisAngleParts([1, 0, 0], w * spec.kneeFlexion);

  // One frame's pose for a pelvis offset (x, y) from the standing frame: the
  // pelvis as low as the planted lifted leg needs, both legs solved onto
  // their feet, then the lifted leg's flexion on top.
  const hip0 = p(lifted.hip);
  const ankle0 = p(lifted.ankle);
  const poseAt = (offset: readonly number[], lift: number, pose: Float64Array): Vec3 => {
    pose.set(pose0);
    const horizontal = Math.hypot(hip0[0] + offset[0] - ankle0[0], hip0[1] + offset[1] - ankle0[1]);
    const drop = Math.min(0, ankle0[2] + Math.sqrt(Math.max(0, reach * reach - horizontal * horizontal)) - hip0[2]);
    const trans: Vec3 = [trans0[0] + offset[0], trans0[1] + offset[1], trans0[2] + drop];
    for (const f of feet) legIk(pose, trans, f.leg, f.ankle, f.foot);
    writeAxisAngleAt(quatMul(hipFlex(lift), quatFromAxisAngleAt(pose, 3 * lifted.hip)), pose, 3 * lifted.hip);
    writeAxisAngleAt(quatMul(kneeFlex(lift), quatFromAxisAngleAt(pose, 3 * lifted.knee)), pose, 3 * lifted.knee);
    return trans;
  };

  const frames = Math.round(keys[keys.length - 1].t * spec.fps) + 1;
  const poses = new Float64Array(72 * frames);
  const trans = new Float64Array(3 * frames);
  const pose = new Float64Array(72);
  const offset = [0, 0];
  for (let f = 0; f < frames; f++) {
    const w = keyframeWeights(keys, f / spec.fps);
    const target = [com0[0] + w.shift * (S[0] - com0[0]), com0[1] + w.shift * (S[1] - com0[1])];
    let t: Vec3 = trans0;
    if (w.shift === 0 && w.lift === 0) {
      // the standing frame itself, bit for bit
      offset[0] = offset[1] = 0;
      pose.set(pose0);
    } else {
      for (let it = 0; it < BALANCE_ITERATIONS; it++) {
        const c = com(pose, poseAt(offset, w.lift, pose));
        if (!(Number.isFinite(c[0]) && Number.isFinite(c[1]))) throw new Error(`lift leg: the centre of mass is not finite at frame ${f}`);
        offset[0] += target[0] - c[0];
        offset[1] += target[1] - c[1];
      }
      t = poseAt(offset, w.lift, pose);
    }
    poses.set(pose, 72 * f);
    trans.set(t, 3 * f);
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

/** The lift-leg motion from the Boxing_Toes.bvh text. */
export function liftLegFromBvh(bvhText: string, com: CentreOfMass): ReferenceMotion {
  return liftLegMotion(demoMotion(bvhText), com);
}
