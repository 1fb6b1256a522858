// Processing of a ReferenceMotion: resampling (slerp rotations, lerp
// translation), the interpolated reference at any time (the controller's
// 240 Hz reference uses the same rule), up-axis conversion, ground alignment,
// facing normalisation, trimming. Every step returns a new motion and appends
// itself to `meta.steps` with what is needed to undo it (`undoLastStep`).
import { datan2 } from './detmath';
import { fkAll } from './fk';
import {
  quatConj, quatFromAxisAngleAt, quatFromAxisAngleParts, quatMul, quatRotate, quatSlerp,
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
