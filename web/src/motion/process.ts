// Processing of a ReferenceMotion: resampling (slerp rotations, lerp
// translation), the interpolated reference at any time (the controller's
// 240 Hz reference uses the same rule), up-axis conversion, ground alignment,
// facing normalisation, trimming, looping. Every step returns a new motion and appends
// itself to `meta.steps` with what is needed to undo it (`undoLastStep`).
import { datan2 } from './detmath';
import { fkAll } from './fk';
import {
  QUAT_IDENTITY, quatConj, quatFromAxisAngleAt, quatFromAxisAngleParts, quatMul, quatRotate, quatSlerp,
  writeAxisAngleAt, type Quat, type Vec3,
} from './rotation';
import { SMPL_REST, smplIndex } from './skeleton';
import type { Axis, ProcessingStep, ReferenceMotion } from './types';

export const DEFAULT_FPS = 30;

function withStep(m: ReferenceMotion, parts: Partial<ReferenceMotion>, step: ProcessingStep): ReferenceMotion {
  return { ...m, ...parts, meta: { ...m.meta, steps: [...m.meta.steps, step] } };
}

/** Pose and translation at time t (seconds, clamped to the clip): slerp per joint, lerp translation. */
export function sampleAt(
  m: ReferenceMotion, t: number,
  poses: Float64Array = new Float64Array(72), trans: Float64Array = new Float64Array(3),
): { poses: Float64Array; trans: Float64Array } {
  const x = Math.min(Math.max(t * m.fps, 0), m.frames - 1);
  const f0 = Math.floor(x);
  const f1 = Math.min(f0 + 1, m.frames - 1);
  const a = x - f0;
  for (let i = 0; i < 3; i++) trans[i] = m.trans[3 * f0 + i] * (1 - a) + m.trans[3 * f1 + i] * a;
  for (let j = 0; j < 24; j++) {
    if (a === 0) { poses.set(m.poses.subarray(72 * f0 + 3 * j, 72 * f0 + 3 * j + 3), 3 * j); continue; }
    const q = quatSlerp(quatFromAxisAngleAt(m.poses, 72 * f0 + 3 * j), quatFromAxisAngleAt(m.poses, 72 * f1 + 3 * j), a);
    writeAxisAngleAt(q, poses, 3 * j);
  }
  return { poses, trans };
}

/** Reference at sub-frame resolution: frame k of the result is time k / rate (e.g. the 240 Hz controller reference). */
export function referenceAt(m: ReferenceMotion, frame: number, rate: number) {
  return sampleAt(m, frame / rate);
}

/** Resamples to `fps` (default 30 Hz); frame k is time k / fps. */
export function resample(m: ReferenceMotion, fps = DEFAULT_FPS, frames?: number): ReferenceMotion {
  const n = frames ?? Math.floor(((m.frames - 1) * fps) / m.fps + 1e-9) + 1;
  const poses = new Float64Array(n * 72);
  const trans = new Float64Array(n * 3);
  for (let k = 0; k < n; k++) sampleAt(m, k / fps, poses.subarray(72 * k, 72 * k + 72), trans.subarray(3 * k, 3 * k + 3));
  return withStep(m, { fps, frames: n, poses, trans }, { op: 'resample', fromFps: m.fps, toFps: fps, fromFrames: m.frames });
}

/** Rotates the whole motion rigidly by q about the world point `about` (root orientation and pelvis). */
function rotateWorld(m: ReferenceMotion, q: Quat, about: Vec3): { poses: Float64Array; trans: Float64Array } {
  const poses = m.poses.slice();
  const trans = m.trans.slice();
  const j0 = SMPL_REST[0];
  for (let f = 0; f < m.frames; f++) {
    writeAxisAngleAt(quatMul(q, quatFromAxisAngleAt(m.poses, 72 * f)), poses, 72 * f);
    const p: Vec3 = [m.trans[3 * f] + j0[0] - about[0], m.trans[3 * f + 1] + j0[1] - about[1], m.trans[3 * f + 2] + j0[2] - about[2]];
    const r = quatRotate(q, p);
    for (let i = 0; i < 3; i++) trans[3 * f + i] = r[i] + about[i] - j0[i];
  }
  return { poses, trans };
}

// Module-level values built by calls are marked pure: bundles that import this
// module for one function (the page's) leave the rest out.
const UP_TO_Z: Record<Axis, Quat> = /* @__PURE__ */ (() => ({
  z: [1, 0, 0, 0],
  '-z': quatFromAxisAngleParts([1, 0, 0], Math.PI),
  y: quatFromAxisAngleParts([1, 0, 0], Math.PI / 2),
  '-y': quatFromAxisAngleParts([1, 0, 0], -Math.PI / 2),
  x: quatFromAxisAngleParts([0, 1, 0], -Math.PI / 2),
  '-x': quatFromAxisAngleParts([0, 1, 0], Math.PI / 2),
}))();

/** Converts a motion whose world up axis is `from` (e.g. a y-up estimator output) to z-up. */
export function convertUpAxis(m: ReferenceMotion, from: Axis): ReferenceMotion {
  const q = UP_TO_Z[from];
  return withStep(m, rotateWorld(m, q, [0, 0, 0]), { op: 'up-axis', from, quat: q });
}

const FOOT_JOINTS = /* @__PURE__ */ ['left_ankle', 'right_ankle', 'left_foot', 'right_foot'].map(smplIndex);

/** Shifts the motion so the lowest foot joint over the whole clip is at z = clearance (default 0). */
export function alignGround(m: ReferenceMotion, clearance = 0): ReferenceMotion {
  const pos = fkAll(m);
  let lo = Infinity;
  for (let f = 0; f < m.frames; f++) for (const j of FOOT_JOINTS) lo = Math.min(lo, pos[f * 72 + 3 * j + 2]);
  const dz = clearance - lo;
  const trans = m.trans.slice();
  for (let f = 0; f < m.frames; f++) trans[3 * f + 2] += dz;
  return withStep(m, { trans }, { op: 'ground', offset: [0, 0, dz] });
}

/** Heading (radians about +z) of the body's forward axis (+z of the SMPL body frame) at `frame`. */
export function heading(m: ReferenceMotion, frame = 0): number {
  const fwd = quatRotate(quatFromAxisAngleAt(m.poses, 72 * frame), [0, 0, 1]);
  return datan2(fwd[1], fwd[0]);
}

/** The heading of the AMASS standing pose (root +90° about x): forward is world −y. */
export const CANONICAL_HEADING = -Math.PI / 2;

/** Rotates about the vertical through the first frame's pelvis so frame 0 faces `toward` (default −y, as AMASS). */
export function normalizeFacing(m: ReferenceMotion, toward = CANONICAL_HEADING): ReferenceMotion {
  const angle = toward - heading(m, 0);
  const j0 = SMPL_REST[0];
  const about: Vec3 = [m.trans[0] + j0[0], m.trans[1] + j0[1], 0];
  const q = quatFromAxisAngleParts([0, 0, 1], angle);
  return withStep(m, rotateWorld(m, q, about), { op: 'facing', angle, about });
}

/** Keeps frames [start, end). */
export function trim(m: ReferenceMotion, start: number, end: number): ReferenceMotion {
  const s = Math.max(0, Math.min(start, m.frames - 1));
  const e = Math.max(s + 1, Math.min(end, m.frames));
  return withStep(m, {
    frames: e - s, poses: m.poses.slice(72 * s, 72 * e), trans: m.trans.slice(3 * s, 3 * e),
  }, { op: 'trim', start: s, end: e, fromFrames: m.frames });
}

/**
 * Repeats a looping clip (`meta.loop` 'wrap': its last frame is its first
 * pose carried on, as DeepMimic's are) to `frames` frames. A cycle is frames
 * 0 … n−1, and cycle c + 1 starts where cycle c ends: cycle c is cycle 0
 * turned about the vertical by c·turn and moved on, where turn and shift
 * take frame 0's heading and pelvis onto frame n−1's (the root's heading
 * change and horizontal displacement over one cycle; height is not carried,
 * so the clip stays on its floor). The files' last frame is only near the
 * carried-on first pose (docs/motion.md measures the seams): what is left
 * (each joint's rotation, the root's tilt, the pelvis height) is spread
 * linearly over the cycle, from −½ of it at frame 0 to +½ at frame n−1, so
 * no frame steps at a seam and no frame moves by more than half the seam.
 * Loop a clip as read (before resampling or trimming: the cycle is the
 * file's frames); undoing keeps cycle 0 with its seam spread.
 */
export function loopMotion(m: ReferenceMotion, frames: number): ReferenceMotion {
  if (m.meta.loop !== 'wrap') throw new Error(`loopMotion: ${m.meta.source} is not a looping clip (Loop "${m.meta.loop ?? 'none'}"; DeepMimic "wrap" clips loop)`);
  if (m.meta.steps.length) throw new Error(`loopMotion: loop ${m.meta.source} as read, before ${m.meta.steps.map((s) => s.op).join(', ')} (a cycle is the file's frames)`);
  if (m.frames < 2 || !Number.isInteger(frames) || frames < 1) throw new Error(`loopMotion: needs a clip of 2 frames or more and a positive frame count, got ${m.frames} and ${frames}`);
  const last = m.frames - 1;
  const j0 = SMPL_REST[0];
  const pelvis = (f: number): Vec3 => [m.trans[3 * f] + j0[0], m.trans[3 * f + 1] + j0[1], m.trans[3 * f + 2] + j0[2]];
  const p0 = pelvis(0), pL = pelvis(last);
  const yawOf = (f: number): Quat => quatFromAxisAngleParts([0, 0, 1], heading(m, f));
  // a root rotation is its heading times its tilt; the heading is carried exactly, the tilt is a joint
  const tilt = (f: number): Quat => quatMul(quatConj(yawOf(f)), quatFromAxisAngleAt(m.poses, 72 * f));
  const local = (f: number, j: number): Quat => (j === 0 ? tilt(f) : quatFromAxisAngleAt(m.poses, 72 * f + 3 * j));
  let turn = heading(m, last) - heading(m, 0);
  turn -= 2 * Math.PI * Math.round(turn / (2 * Math.PI));
  const yaw = quatFromAxisAngleParts([0, 0, 1], turn);
  // The seam: per joint, what takes the last frame onto the first.
  const seam: Quat[] = Array.from({ length: 24 }, (_, j) => quatMul(local(0, j), quatConj(local(last, j))));
  const dz = p0[2] - pL[2];
  const spread = (j: number, s: number): Quat => (s >= 0 ? quatSlerp(QUAT_IDENTITY, seam[j], s) : quatConj(quatSlerp(QUAT_IDENTITY, seam[j], -s)));
  const poses = new Float64Array(frames * 72), trans = new Float64Array(frames * 3);
  let cycle = 0, rot: Quat = [1, 0, 0, 0], start: Vec3 = p0; // cycle c: turned by rot = yaw^c, frame 0's pelvis at start = M^c(p0)
  for (let i = 0; i < frames; i++) {
    const c = i === 0 ? 0 : Math.floor((i - 1) / last);
    for (; cycle < c; cycle++) {
      const d = quatRotate(yaw, [start[0] - p0[0], start[1] - p0[1], 0]);
      start = [d[0] + pL[0], d[1] + pL[1], p0[2]];
      rot = quatMul(yaw, rot);
    }
    const k = i - c * last, s = k / last - 0.5;
    for (let j = 0; j < 24; j++) {
      const q = quatMul(spread(j, s), local(k, j));
      writeAxisAngleAt(j === 0 ? quatMul(quatMul(rot, yawOf(k)), q) : q, poses, 72 * i + 3 * j);
    }
    const p = pelvis(k);
    const d = quatRotate(rot, [p[0] - p0[0], p[1] - p0[1], 0]);
    trans[3 * i] = start[0] + d[0] - j0[0];
    trans[3 * i + 1] = start[1] + d[1] - j0[1];
    trans[3 * i + 2] = p[2] + dz * s - j0[2];
  }
  return withStep(m, { frames, poses, trans }, { op: 'loop', fromFrames: m.frames, toFrames: frames, turn, shift: [pL[0] - p0[0], pL[1] - p0[1]] });
}

/** Undoes the last processing step (resampling back is interpolation, not the original samples;
 *  trimming back pads with the edge frames). */
export function undoLastStep(m: ReferenceMotion): ReferenceMotion {
  const step = m.meta.steps[m.meta.steps.length - 1];
  if (!step) return m;
  const meta = { ...m.meta, steps: m.meta.steps.slice(0, -1) };
  const out = (parts: Partial<ReferenceMotion>): ReferenceMotion => ({ ...m, ...parts, meta });
  switch (step.op) {
    case 'resample': {
      const r = resample(m, step.fromFps, step.fromFrames);
      return out({ fps: r.fps, frames: r.frames, poses: r.poses, trans: r.trans });
    }
    case 'up-axis':
      return out(rotateWorld(m, quatConj(step.quat), [0, 0, 0]));
    case 'ground': {
      const trans = m.trans.slice();
      for (let f = 0; f < m.frames; f++) for (let i = 0; i < 3; i++) trans[3 * f + i] -= step.offset[i];
      return out({ trans });
    }
    case 'facing':
      return out(rotateWorld(m, quatFromAxisAngleParts([0, 0, 1], -step.angle), step.about));
    case 'loop':
      return out({ frames: step.fromFrames, poses: m.poses.slice(0, 72 * step.fromFrames), trans: m.trans.slice(0, 3 * step.fromFrames) });
    case 'trim': {
      const n = step.fromFrames;
      const poses = new Float64Array(n * 72), trans = new Float64Array(n * 3);
      for (let f = 0; f < n; f++) {
        const src = Math.min(Math.max(f - step.start, 0), m.frames - 1);
        poses.set(m.poses.subarray(72 * src, 72 * src + 72), 72 * f);
        trans.set(m.trans.subarray(3 * src, 3 * src + 3), 3 * f);
      }
      return out({ frames: n, poses, trans });
    }
  }
}
