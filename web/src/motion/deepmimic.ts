// DeepMimic motion text ("humanoid3d" clips, as pybullet ships them): JSON
// `{"Loop": "wrap"|"none", "Frames": [[dt, root pos x y z, root quat w x y z,
// chest quat, neck quat, R hip quat, R knee angle, R ankle quat, R shoulder
// quat, R elbow angle, the same six for the left], …]}`, 44 numbers a frame,
// y-up, metres, rotations local to the parent. Read into the BVH path's
// intermediate (a BvhFile: the humanoid3d skeleton's offsets and per-frame
// rotation channels), so that one retarget (bvh-retarget.ts, preset
// 'deepmimic' in bvh-presets.ts) takes every skeleton to SMPL-24.
import { makeJoint, type BvhChannel, type BvhFile, type BvhJoint } from './bvh';
import { retargetBvh, type BvhReadOptions } from './bvh-retarget';
import { MotionFormatError } from './errors';
import { parseJsonDocument } from './json';
import { eulerFromQuat, quatNormalize, quatSlerp, type Quat, type Vec3 } from './rotation';
import type { ReferenceMotion } from './types';

/** Numbers per frame: dt, root position (3), root rotation (4), 8 ball joints × 4, 4 revolute joints × 1. */
export const DEEPMIMIC_FRAME_WIDTH = 44;

/** Bounds that keep reading cheap on hostile input (a 1 h clip at 60 Hz is ~200 k frames, ~190 MB of text). */
export const DEEPMIMIC_LIMITS = { maxChars: 256 * 1024 * 1024, maxFrames: 1_000_000 };

/**
 * A frame time counts as regular within this share of the median; DeepMimic
 * writes them rounded (0.033332 for 30 Hz). An irregular clip (humanoid3d_roll
 * has one frame of twice the others') is resampled on the median frame time.
 */
const DT_TOLERANCE = 0.01;

/** A quaternion shorter than this carries no rotation: an error, not a guess. */
const MIN_QUAT_NORM = 1e-6;

type Kind = 'free' | 'ball' | 'revolute' | 'fixed';

interface DmJoint {
  name: string;
  parent: string | null;
  offset: Vec3;
  kind: Kind;
  /** first value of the joint in a frame (-1: a fixed point of ours, not in the file) */
  at: number;
}

// Offsets: pybullet 3.2.7's pybullet_data/humanoid/humanoid.urdf joint origins
// (the same character as DeepMimic's data/characters/humanoid3d.txt), times
// the globalScaling 0.25 that pybullet_envs/deep_mimic loads it with. The body
// faces +x, +y is up, +z is its right. Knees and elbows are revolute about z
// (URDF axis 0 0 1; knee limits [-3.14, 0]: a negative angle swings the shin
// back; elbow [0, 3.14]: a positive one swings the forearm forward).
// `head` and `*_toe` are ours (the URDF has none): the head is the centre of
// the neck link's sphere (0.7 × 0.25 above the neck joint); the toe is a
// point in the foot box (x −0.044…0.134, sole 0.050 below the ankle) placed
// so that ankle → toe points as SMPL's rest ankle → foot does (0.119 forward,
// 0.056 down), so a flat DeepMimic foot maps to a flat SMPL foot.
const side = (s: 'right' | 'left', z: number, base: number): DmJoint[] => [
  { name: `${s}_hip`, parent: 'root', offset: [0, 0, 0.084887 * z], kind: 'ball', at: base },
  { name: `${s}_knee`, parent: `${s}_hip`, offset: [0, -0.421546, 0], kind: 'revolute', at: base + 4 },
  { name: `${s}_ankle`, parent: `${s}_knee`, offset: [0, -0.40987, 0], kind: 'ball', at: base + 5 },
  { name: `${s}_toe`, parent: `${s}_ankle`, offset: [0.085, -0.04, 0], kind: 'fixed', at: -1 },
  { name: `${s}_shoulder`, parent: 'chest', offset: [-0.02405, 0.2435, 0.18311 * z], kind: 'ball', at: base + 9 },
  { name: `${s}_elbow`, parent: `${s}_shoulder`, offset: [0, -0.274788, 0], kind: 'revolute', at: base + 13 },
  { name: `${s}_wrist`, parent: `${s}_elbow`, offset: [0, -0.258947, 0], kind: 'fixed', at: -1 },
];

export const DEEPMIMIC_SKELETON: readonly DmJoint[] = [
  { name: 'root', parent: null, offset: [0, 0, 0], kind: 'free', at: 1 },
  { name: 'chest', parent: 'root', offset: [0, 0.236151, 0], kind: 'ball', at: 8 },
  { name: 'neck', parent: 'chest', offset: [0, 0.223894, 0], kind: 'ball', at: 12 },
  { name: 'head', parent: 'neck', offset: [0, 0.175, 0], kind: 'fixed', at: -1 },
  ...side('right', 1, 16),
  ...side('left', -1, 30),
];

/** What each value of a frame is, for error messages. */
function valueName(i: number): string {
  if (i === 0) return 'dt';
  for (const j of DEEPMIMIC_SKELETON) {
    const n = j.kind === 'free' ? 7 : j.kind === 'ball' ? 4 : j.kind === 'revolute' ? 1 : 0;
    if (i >= j.at && i < j.at + n) return j.kind === 'free' ? (i < 4 ? 'root position' : 'root rotation') : `${j.name} ${j.kind === 'ball' ? 'rotation' : 'angle'}`;
  }
  return '?';
}

const ROTATION: BvhChannel[] = ['Zrotation', 'Yrotation', 'Xrotation'];
const CHANNELS: Record<Kind, BvhChannel[]> = {
  free: ['Xposition', 'Yposition', 'Zposition', ...ROTATION],
  ball: ROTATION,
  revolute: ['Zrotation'],
  fixed: [],
};

/** The 44-number rows of a parsed DeepMimic document, checked; and its Loop. */
function checkedFrames(doc: unknown, file: string): { rows: Float64Array[]; loop: 'wrap' | 'none' } {
  if (!doc || typeof doc !== 'object' || Array.isArray(doc)) throw new MotionFormatError(file, '(document)', 'a JSON object with "Loop" and "Frames" (DeepMimic)');
  const d = doc as Record<string, unknown>;
  const loop = d.Loop ?? 'none';
  if (loop !== 'wrap' && loop !== 'none') throw new MotionFormatError(file, 'Loop', '"wrap" or "none"', `got ${JSON.stringify(loop)?.slice(0, 40)}`);
  const frames = d.Frames;
  if (!Array.isArray(frames)) throw new MotionFormatError(file, 'Frames', `an array of frames of ${DEEPMIMIC_FRAME_WIDTH} numbers`, `got ${frames === undefined ? 'none' : typeof frames}`);
  if (frames.length < 2) throw new MotionFormatError(file, 'Frames', 'at least 2 frames', `got ${frames.length}`);
  if (frames.length > DEEPMIMIC_LIMITS.maxFrames) throw new MotionFormatError(file, 'Frames', `at most ${DEEPMIMIC_LIMITS.maxFrames} frames`, `got ${frames.length}`);
  const rows = frames.map((row: unknown, f) => {
    if (!Array.isArray(row) || row.length !== DEEPMIMIC_FRAME_WIDTH) {
      throw new MotionFormatError(file, `Frames[${f}]`, `${DEEPMIMIC_FRAME_WIDTH} numbers (dt, root position 3, root rotation 4, chest 4, neck 4, then per side hip 4, knee 1, ankle 4, shoulder 4, elbow 1)`,
        Array.isArray(row) ? `got ${row.length}` : `got ${typeof row}`);
    }
    const out = new Float64Array(DEEPMIMIC_FRAME_WIDTH);
    row.forEach((v: unknown, i) => {
      if (typeof v !== 'number' || !Number.isFinite(v)) throw new MotionFormatError(file, `Frames[${f}][${i}]`, `a finite number (${valueName(i)})`, `got ${JSON.stringify(v)?.slice(0, 40)}`);
      out[i] = v;
    });
    for (const j of DEEPMIMIC_SKELETON) {
      const q = j.kind === 'free' ? j.at + 3 : j.kind === 'ball' ? j.at : -1;
      if (q < 0) continue;
      if (Math.hypot(out[q], out[q + 1], out[q + 2], out[q + 3]) < MIN_QUAT_NORM) {
        throw new MotionFormatError(file, `Frames[${f}][${q}:${q + 4}]`, `a rotation quaternion (w x y z) of non-zero length (${j.name})`, 'got length 0');
      }
    }
    return out;
  });
  return { rows, loop };
}

/** Frame time of the clip; irregular rows are resampled on the median frame time (with a note). */
function regularFrames(rows: Float64Array[], file: string): { rows: Float64Array[]; dt: number; warnings: string[] } {
  const dts = rows.slice(0, -1).map((r) => r[0]); // the last frame's dt is its (unused) duration, 0 in DeepMimic's files
  dts.forEach((dt, f) => {
    if (!(dt > 0) || dt > 10) throw new MotionFormatError(file, `Frames[${f}][0]`, 'a frame duration dt in (0, 10] seconds', `got ${dt}`);
  });
  if (rows[rows.length - 1][0] < 0) throw new MotionFormatError(file, `Frames[${rows.length - 1}][0]`, 'a frame duration dt ≥ 0', `got ${rows[rows.length - 1][0]}`);
  const dt = [...dts].sort((a, b) => a - b)[Math.floor(dts.length / 2)];
  const odd = dts.findIndex((x) => Math.abs(x - dt) > DT_TOLERANCE * dt);
  if (odd < 0) return { rows, dt, warnings: [] };
  const times = [0];
  for (const x of dts) times.push(times[times.length - 1] + x);
  const n = Math.floor(times[times.length - 1] / dt + 1e-6) + 1;
  const out: Float64Array[] = [];
  let k = 0;
  for (let i = 0; i < n; i++) {
    const t = i * dt;
    while (k < rows.length - 2 && times[k + 1] < t) k++;
    out.push(lerpRow(rows[k], rows[k + 1], Math.min(1, (t - times[k]) / (times[k + 1] - times[k]))));
  }
  const note = `frame times are irregular (Frames[${odd}] lasts ${dts[odd].toFixed(4)} s, the median frame ${dt.toFixed(4)} s): ` +
    `resampled on the median frame time (${rows.length} → ${n} frames)`;
  return { rows: out, dt, warnings: [note] };
}

/** A frame between two frames: positions and angles lerped, quaternions slerped. */
function lerpRow(a: Float64Array, b: Float64Array, s: number): Float64Array {
  const out = new Float64Array(DEEPMIMIC_FRAME_WIDTH);
  for (let i = 0; i < DEEPMIMIC_FRAME_WIDTH; i++) out[i] = a[i] + (b[i] - a[i]) * s;
  for (const j of DEEPMIMIC_SKELETON) {
    const q = j.kind === 'free' ? j.at + 3 : j.kind === 'ball' ? j.at : -1;
    if (q >= 0) out.set(quatSlerp(quatAt(a, q), quatAt(b, q), s), q);
  }
  return out;
}

const quatAt = (r: Float64Array, i: number): Quat => quatNormalize([r[i], r[i + 1], r[i + 2], r[i + 3]]);

const DEG = 180 / Math.PI;

/** The humanoid3d skeleton and the rows as a BvhFile (rotation channels z y x in degrees, as the BVH path reads them). */
export function deepMimicBvh(rows: readonly Float64Array[], dt: number, file: string, warnings: string[] = []): BvhFile {
  const joints: BvhJoint[] = [];
  let start = 0;
  for (const j of DEEPMIMIC_SKELETON) {
    const parent = j.parent === null ? -1 : joints.findIndex((x) => x.name === j.parent);
    joints.push(makeJoint(j.name, parent, j.offset, CHANNELS[j.kind], start));
    start += CHANNELS[j.kind].length;
  }
  const data = new Float64Array(rows.length * start);
  rows.forEach((r, f) => {
    let c = f * start;
    for (const j of DEEPMIMIC_SKELETON) {
      if (j.kind === 'free') {
        data.set(r.subarray(j.at, j.at + 3), c);
        c += 3;
      }
      if (j.kind === 'free' || j.kind === 'ball') {
        const e = eulerFromQuat(quatAt(r, j.kind === 'free' ? j.at + 3 : j.at), ['z', 'y', 'x']);
        for (let i = 0; i < 3; i++) data[c++] = e[i] * DEG;
      } else if (j.kind === 'revolute') {
        data[c++] = r[j.at] * DEG;
      }
    }
  });
  return { file, joints, frames: rows.length, frameTime: dt, channelsPerFrame: start, data, warnings };
}

/** A DeepMimic motion from its parsed JSON document, retargeted to SMPL-24 at its own frame rate. */
export function deepMimicFromJson(doc: unknown, file: string, options: BvhReadOptions = {}): ReferenceMotion {
  const { rows: raw, loop } = checkedFrames(doc, file);
  const { rows, dt, warnings } = regularFrames(raw, file);
  // The format fixes the axes and units: detecting them would fail on the
  // clips spent lying (getups, crawl). What the user gives still wins.
  const m = retargetBvh(deepMimicBvh(rows, dt, file, warnings), {
    ...options, preset: 'deepmimic', upAxis: options.upAxis ?? 'y', units: options.units ?? 'm',
  });
  const r = m.meta.retarget!;
  return {
    ...m,
    meta: {
      ...m.meta,
      format: 'deepmimic',
      sourceFrames: raw.length,
      loop,
      retarget: {
        ...r,
        upReason: options.upAxis ? r.upReason : 'DeepMimic motions are y-up',
        unitsReason: options.units ? r.unitsReason : 'DeepMimic motions are in metres',
      },
    },
  };
}

/** Whether a parsed .json document is a DeepMimic motion (a top-level "Frames" array) rather than ours. */
export function isDeepMimicJson(doc: unknown): boolean {
  return !!doc && typeof doc === 'object' && Array.isArray((doc as Record<string, unknown>).Frames);
}

/** Reads DeepMimic motion text (.txt) into a ReferenceMotion retargeted to SMPL-24. */
export function readDeepMimic(text: string, file: string, options: BvhReadOptions = {}): ReferenceMotion {
  if (text.length > DEEPMIMIC_LIMITS.maxChars) throw new MotionFormatError(file, '(file size)', `a DeepMimic text of at most ${DEEPMIMIC_LIMITS.maxChars} characters`, `got ${text.length}`);
  // a .txt that is not JSON says what a .txt is read as
  return deepMimicFromJson(parseJsonDocument(text, file, 'a DeepMimic motion: valid JSON {"Loop": …, "Frames": […]}'), file, options);
}
