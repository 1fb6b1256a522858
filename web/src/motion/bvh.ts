// BVH reading: hierarchy (any tree, any channel order) and motion data, with
// bounded work on hostile input, plus world-space forward kinematics of the
// BVH's own skeleton (the reference the retargeting is checked against).
import { MotionFormatError } from './errors';
import { quatFromEuler, quatMul, quatRotate, type EulerAxis, type Quat, type Vec3 } from './rotation';

export type BvhChannel = 'Xposition' | 'Yposition' | 'Zposition' | 'Xrotation' | 'Yrotation' | 'Zrotation';
const CHANNELS: readonly string[] = ['Xposition', 'Yposition', 'Zposition', 'Xrotation', 'Yrotation', 'Zrotation'];

export interface BvhJoint {
  name: string;
  parent: number;           // index into joints, -1 for the root
  offset: Vec3;
  channels: BvhChannel[];
  channelStart: number;     // index of this joint's first channel within a frame
  endSite?: Vec3;           // offset of the End Site, when the joint has one
  // Derived once at parse time for fast per-frame FK:
  rotationOrder: EulerAxis[];
  rotationSlots: number[];  // channel index of each rotation channel, in order
  positionSlots: [number, number, number]; // channel index of X/Y/Z position, -1 if absent
}

export interface BvhFile {
  file: string;
  joints: BvhJoint[];
  frames: number;
  frameTime: number;        // seconds
  channelsPerFrame: number;
  data: Float64Array;       // frames × channelsPerFrame, as written (degrees, file units)
  warnings: string[];       // tolerated irregularities (e.g. more frame lines than declared)
}

/** Upper bounds that keep parsing bounded on hostile input. */
export const BVH_LIMITS = { maxJoints: 1000, maxDepth: 256, maxFrames: 10_000_000, maxChannels: 6 };

class Tokens {
  private pos = 0;
  line = 1;
  constructor(private readonly text: string, private readonly end: number) {}
  next(): string | undefined {
    const t = this.text;
    let i = this.pos;
    while (i < this.end && t.charCodeAt(i) <= 32) {
      if (t.charCodeAt(i) === 10) this.line++;
      i++;
    }
    if (i >= this.end) { this.pos = i; return undefined; }
    const s = i;
    while (i < this.end && t.charCodeAt(i) > 32) i++;
    this.pos = i;
    return t.slice(s, i);
  }
}

/** Parses a BVH file's text. Errors are MotionFormatError naming `file` and the field. */
export function parseBvh(text: string, file: string): BvhFile {
  const motionAt = findMotionKeyword(text);
  if (motionAt < 0) throw new MotionFormatError(file, 'MOTION', "a 'MOTION' section after the HIERARCHY");
  const joints = parseHierarchy(text, motionAt, file);
  const channelsPerFrame = joints.reduce((n, j) => n + j.channels.length, 0);
  const { frames, frameTime, data, warnings } = parseMotion(text, motionAt + 'MOTION'.length, channelsPerFrame, file);
  return { file, joints, frames, frameTime, channelsPerFrame, data, warnings };
}

function findMotionKeyword(text: string): number {
  const re = /(^|\s)MOTION(\s|$)/g;
  const m = re.exec(text);
  return m ? m.index + m[1].length : -1;
}

function parseNumber(tok: string | undefined, file: string, field: string): number {
  const v = tok === undefined ? NaN : Number(tok);
  if (!Number.isFinite(v)) throw new MotionFormatError(file, field, 'a finite number', tok === undefined ? 'end of file' : `got '${tok.slice(0, 40)}'`);
  return v;
}

function parseHierarchy(text: string, end: number, file: string): BvhJoint[] {
  const tk = new Tokens(text, end);
  const head = tk.next();
  if (head !== 'HIERARCHY') throw new MotionFormatError(file, 'HIERARCHY', "the file to start with 'HIERARCHY'", head === undefined ? 'empty' : `got '${head.slice(0, 40)}'`);
  if (tk.next() !== 'ROOT') throw new MotionFormatError(file, `HIERARCHY (line ${tk.line})`, "'ROOT'");
  const joints: BvhJoint[] = [];
  let channelStart = 0;
  // Stack of open blocks: a joint index, or -2 for an End Site block.
  const stack: number[] = [];
  let pendingJoint = true;
  let pendingEnd = false;
  let name = tk.next() ?? '';
  for (;;) {
    if (pendingJoint || pendingEnd) {
      const where = pendingJoint ? `joint '${name}'` : `End Site of '${joints[stack[stack.length - 1]]?.name}'`;
      if (tk.next() !== '{') throw new MotionFormatError(file, `${where} (line ${tk.line})`, "'{'");
      if (tk.next() !== 'OFFSET') throw new MotionFormatError(file, `${where} (line ${tk.line})`, "'OFFSET'");
      const offset: Vec3 = [0, 0, 0];
      for (let k = 0; k < 3; k++) offset[k] = parseNumber(tk.next(), file, `${where} OFFSET (line ${tk.line})`);
      if (pendingEnd) {
        const owner = joints[stack[stack.length - 1]];
        owner.endSite = offset;
        if (tk.next() !== '}') throw new MotionFormatError(file, `${where} (line ${tk.line})`, "'}' closing the End Site");
        pendingEnd = false;
      } else {
        if (joints.length >= BVH_LIMITS.maxJoints) throw new MotionFormatError(file, 'HIERARCHY', `at most ${BVH_LIMITS.maxJoints} joints`);
        if (stack.length >= BVH_LIMITS.maxDepth) throw new MotionFormatError(file, 'HIERARCHY', `nesting depth at most ${BVH_LIMITS.maxDepth}`);
        if (tk.next() !== 'CHANNELS') throw new MotionFormatError(file, `${where} (line ${tk.line})`, "'CHANNELS'");
        const nTok = tk.next();
        const n = Number(nTok);
        if (!Number.isInteger(n) || n < 0 || n > BVH_LIMITS.maxChannels) {
          throw new MotionFormatError(file, `${where} CHANNELS (line ${tk.line})`, `a channel count 0..${BVH_LIMITS.maxChannels}`, `got '${String(nTok).slice(0, 40)}'`);
        }
        const channels: BvhChannel[] = [];
        for (let k = 0; k < n; k++) {
          const c = tk.next() ?? '';
          if (!CHANNELS.includes(c)) throw new MotionFormatError(file, `${where} CHANNELS (line ${tk.line})`, `one of ${CHANNELS.join(', ')}`, `got '${c.slice(0, 40)}'`);
          if (channels.includes(c as BvhChannel)) throw new MotionFormatError(file, `${where} CHANNELS (line ${tk.line})`, 'each channel at most once', `'${c}' repeated`);
          channels.push(c as BvhChannel);
        }
        joints.push(makeJoint(name, stack.length ? stack[stack.length - 1] : -1, offset, channels, channelStart));
        channelStart += n;
        stack.push(joints.length - 1);
        pendingJoint = false;
      }
      continue;
    }
    const tok = tk.next();
    if (tok === undefined) {
      if (stack.length) throw new MotionFormatError(file, `joint '${joints[stack[stack.length - 1]].name}'`, "'}' closing the joint before MOTION");
      break;
    }
    if (tok === '}') {
      if (!stack.length) throw new MotionFormatError(file, `HIERARCHY (line ${tk.line})`, 'no unmatched }');
      stack.pop();
      if (!stack.length) {
        const rest = tk.next();
        if (rest !== undefined) throw new MotionFormatError(file, `HIERARCHY (line ${tk.line})`, 'one ROOT joint followed by MOTION', `got '${rest.slice(0, 40)}'`);
        break;
      }
    } else if (tok === 'JOINT') {
      if (!stack.length) throw new MotionFormatError(file, `HIERARCHY (line ${tk.line})`, 'JOINT inside a joint');
      name = tk.next() ?? '';
      pendingJoint = true;
    } else if (tok === 'End') {
      if (tk.next() !== 'Site') throw new MotionFormatError(file, `HIERARCHY (line ${tk.line})`, "'End Site'");
      pendingEnd = true;
    } else {
      throw new MotionFormatError(file, `HIERARCHY (line ${tk.line})`, "'JOINT', 'End Site' or '}'", `got '${tok.slice(0, 40)}'`);
    }
  }
  const seen = new Set<string>();
  for (const j of joints) {
    if (seen.has(j.name)) throw new MotionFormatError(file, `joint '${j.name}'`, 'unique joint names');
    seen.add(j.name);
  }
  return joints;
}

export function makeJoint(name: string, parent: number, offset: Vec3, channels: BvhChannel[], channelStart: number): BvhJoint {
  const rotationOrder: EulerAxis[] = [];
  const rotationSlots: number[] = [];
  const positionSlots: [number, number, number] = [-1, -1, -1];
  channels.forEach((c, k) => {
    const axis = c[0].toLowerCase() as EulerAxis;
    if (c.endsWith('rotation')) { rotationOrder.push(axis); rotationSlots.push(channelStart + k); }
    else positionSlots['xyz'.indexOf(axis)] = channelStart + k;
  });
  return { name, parent, offset, channels, channelStart, rotationOrder, rotationSlots, positionSlots };
}

function parseMotion(text: string, start: number, channels: number, file: string) {
  let pos = start;
  const readLine = (): string | undefined => {
    if (pos >= text.length) return undefined;
    let nl = text.indexOf('\n', pos);
    if (nl < 0) nl = text.length;
    const line = text.slice(pos, nl);
    pos = nl + 1;
    return line;
  };
  // Header lines: "Frames: N" and "Frame Time: dt" (skipping blank lines).
  let line = readLine();
  while (line !== undefined && line.trim() === '') line = readLine();
  const fm = line === undefined ? null : /^\s*Frames:\s*(\S+)\s*$/.exec(line);
  if (!fm) throw new MotionFormatError(file, 'Frames', "'Frames: <count>' after MOTION", line === undefined ? 'end of file' : `got '${line.trim().slice(0, 40)}'`);
  const frames = Number(fm[1]);
  if (!Number.isInteger(frames) || frames < 1) throw new MotionFormatError(file, 'Frames', 'a positive integer frame count', `got '${fm[1].slice(0, 40)}'`);
  if (frames > BVH_LIMITS.maxFrames) throw new MotionFormatError(file, 'Frames', `at most ${BVH_LIMITS.maxFrames} frames`, `claims ${frames}`);
  line = readLine();
  const tm = line === undefined ? null : /^\s*Frame\s+Time:\s*(\S+)\s*$/.exec(line);
  if (!tm) throw new MotionFormatError(file, 'Frame Time', "'Frame Time: <seconds>' after Frames", line === undefined ? 'end of file' : `got '${line.trim().slice(0, 40)}'`);
  const frameTime = Number(tm[1]);
  if (!Number.isFinite(frameTime) || frameTime <= 0 || frameTime > 10) throw new MotionFormatError(file, 'Frame Time', 'a frame time in (0, 10] seconds', `got '${tm[1].slice(0, 40)}'`);
  // Each value takes at least two characters ("0 " or "0\n"): a count the
  // remaining text cannot hold is rejected before anything is allocated.
  const needed = frames * Math.max(channels, 1) * 2 - 1;
  if (needed > text.length - pos + 1) {
    throw new MotionFormatError(file, 'Frames', `no more frames than the data holds`, `claims ${frames} frames of ${channels} channels, the remaining ${text.length - pos} characters cannot hold them`);
  }
  const data = new Float64Array(frames * channels);
  const warnings: string[] = [];
  let f = 0;
  let lineNo = 1;
  for (let i = 0; i < pos; i++) if (text.charCodeAt(i) === 10) lineNo++;
  for (line = readLine(); line !== undefined; line = readLine(), lineNo++) {
    const trimmed = line.trim();
    if (trimmed === '') continue;
    if (f >= frames) {
      // Real files (Boxing_Toes.bvh among them) carry a line more than they
      // declare; like other readers we trust 'Frames' and say so.
      let extra = 0;
      for (; line !== undefined; line = readLine()) if (line.trim() !== '') extra++;
      warnings.push(`${extra} frame line(s) after the ${frames} declared in 'Frames' were ignored`);
      break;
    }
    const parts = trimmed.split(/\s+/);
    if (parts.length !== channels) {
      throw new MotionFormatError(file, `frame ${f} (line ${lineNo})`, `${channels} values, one per channel of the HIERARCHY`, `got ${parts.length}`);
    }
    const base = f * channels;
    for (let k = 0; k < channels; k++) {
      const v = Number(parts[k]);
      if (!Number.isFinite(v)) throw new MotionFormatError(file, `frame ${f} (line ${lineNo}) channel ${k}`, 'a finite number', `got '${parts[k].slice(0, 40)}'`);
      data[base + k] = v;
    }
    f++;
  }
  if (f !== frames) throw new MotionFormatError(file, 'Frames', `${frames} frame lines as declared`, `found ${f}`);
  return { frames, frameTime, data, warnings };
}

const DEG = Math.PI / 180;

/** Local rotation of joint j at frame f (channels in file order, R = R_1·R_2·R_3). */
export function bvhLocalRotation(bvh: BvhFile, j: number, f: number): Quat {
  const joint = bvh.joints[j];
  const base = f * bvh.channelsPerFrame;
  const angles = joint.rotationSlots.map((s) => bvh.data[base + s] * DEG);
  return quatFromEuler(angles, joint.rotationOrder);
}

export interface BvhPose {
  positions: Vec3[];   // world joint positions, file units and axes
  rotations: Quat[];   // world joint rotations
}

/** World transforms of every joint at frame f; `rest` ignores the motion data (all channels zero). */
export function bvhWorld(bvh: BvhFile, f: number, rest = false): BvhPose {
  const n = bvh.joints.length;
  const positions: Vec3[] = new Array(n);
  const rotations: Quat[] = new Array(n);
  const base = f * bvh.channelsPerFrame;
  for (let j = 0; j < n; j++) {
    const joint = bvh.joints[j];
    const local: Vec3 = [joint.offset[0], joint.offset[1], joint.offset[2]];
    let r: Quat = [1, 0, 0, 0];
    if (!rest) {
      for (let k = 0; k < 3; k++) if (joint.positionSlots[k] >= 0) local[k] += bvh.data[base + joint.positionSlots[k]];
      r = bvhLocalRotation(bvh, j, f);
    }
    if (joint.parent < 0) {
      positions[j] = local;
      rotations[j] = r;
    } else {
      const pr = rotations[joint.parent];
      const d = quatRotate(pr, local);
      const pp = positions[joint.parent];
      positions[j] = [pp[0] + d[0], pp[1] + d[1], pp[2] + d[2]];
      rotations[j] = quatMul(pr, r);
    }
  }
  return { positions, rotations };
}
