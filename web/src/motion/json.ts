// Our own JSON motion format (also the export format). Schema: docs/motion.md.
import { MotionFormatError, requireFinite } from './errors';
import { SMPL_NAMES } from './skeleton';
import type { MotionMeta, ReferenceMotion } from './types';

export const MOTION_JSON_FORMAT = 'mocon-motion';
export const MOTION_JSON_VERSION = 1;

export interface MotionJson {
  format: typeof MOTION_JSON_FORMAT;
  version: typeof MOTION_JSON_VERSION;
  fps: number;
  frames: number;
  joints: string[];       // the 24 SMPL joint names, in pose order
  trans: number[][];      // frames × 3, metres, world z-up
  poses: number[][];      // frames × 72, axis-angle, local, root first
  betas?: number[];
  meta?: MotionMeta;
}

export function writeMotionJson(motion: ReferenceMotion): string {
  const doc: MotionJson = {
    format: MOTION_JSON_FORMAT,
    version: MOTION_JSON_VERSION,
    fps: motion.fps,
    frames: motion.frames,
    joints: [...SMPL_NAMES],
    trans: Array.from({ length: motion.frames }, (_, f) => Array.from(motion.trans.subarray(3 * f, 3 * f + 3))),
    poses: Array.from({ length: motion.frames }, (_, f) => Array.from(motion.poses.subarray(72 * f, 72 * f + 72))),
    ...(motion.betas ? { betas: Array.from(motion.betas) } : {}),
    meta: motion.meta,
  };
  return JSON.stringify(doc);
}

function rows(file: string, field: string, value: unknown, frames: number, width: number): Float64Array {
  if (!Array.isArray(value) || value.length !== frames) {
    throw new MotionFormatError(file, field, `an array of ${frames} rows`, Array.isArray(value) ? `got ${value.length}` : `got ${typeof value}`);
  }
  const out = new Float64Array(frames * width);
  for (let f = 0; f < frames; f++) {
    const row = value[f];
    if (!Array.isArray(row) || row.length !== width) throw new MotionFormatError(file, `${field}[${f}]`, `${width} numbers`, Array.isArray(row) ? `got ${row.length}` : `got ${typeof row}`);
    for (let i = 0; i < width; i++) {
      const v = row[i];
      if (typeof v !== 'number' || !Number.isFinite(v)) throw new MotionFormatError(file, `${field}[${f}][${i}]`, 'a finite number', `got ${JSON.stringify(v)}`);
      out[f * width + i] = v;
    }
  }
  return out;
}

/**
 * Parses a JSON document for the readers (ours and DeepMimic's). Python's
 * json module writes NaN and Infinity bare, which is not JSON: such tokens are
 * read as the strings "NaN" / "Infinity", so that the reader's check of each
 * value names the field that holds one instead of failing on the whole text.
 */
export function parseJsonDocument(text: string, file: string, expected = 'valid JSON'): unknown {
  if (text.trim() === '') throw new MotionFormatError(file, 'json', expected, 'the file is empty');
  try {
    return JSON.parse(text);
  } catch (e) {
    const tolerant = text.replace(/(?<=[[,:]\s*)(-?Infinity|NaN)(?=\s*[\],}])/g, '"$1"');
    if (tolerant !== text) {
      try { return JSON.parse(tolerant); } catch { /* the original error says more */ }
    }
    throw new MotionFormatError(file, 'json', expected, (e as Error).message);
  }
}

/** Our JSON format from its parsed document. */
export function motionFromJson(doc: unknown, file: string): ReferenceMotion {
  if (!doc || typeof doc !== 'object' || Array.isArray(doc)) throw new MotionFormatError(file, '(document)', 'a JSON object');
  const d = doc as Record<string, unknown>;
  if (d.format !== MOTION_JSON_FORMAT) throw new MotionFormatError(file, 'format', `"${MOTION_JSON_FORMAT}"`, `got ${JSON.stringify(d.format)?.slice(0, 40)}`);
  if (d.version !== MOTION_JSON_VERSION) throw new MotionFormatError(file, 'version', `${MOTION_JSON_VERSION}`, `got ${JSON.stringify(d.version)?.slice(0, 40)}`);
  const fps = d.fps;
  if (typeof fps !== 'number' || !(fps > 0) || fps > 10000) throw new MotionFormatError(file, 'fps', 'a frame rate in (0, 10000]', `got ${JSON.stringify(fps)?.slice(0, 40)}`);
  const frames = d.frames;
  if (typeof frames !== 'number' || !Number.isInteger(frames) || frames < 1) throw new MotionFormatError(file, 'frames', 'a positive integer', `got ${JSON.stringify(frames)?.slice(0, 40)}`);
  if (d.joints !== undefined && (!Array.isArray(d.joints) || d.joints.join() !== SMPL_NAMES.join())) {
    throw new MotionFormatError(file, 'joints', 'the 24 SMPL joint names in SMPL order');
  }
  const trans = rows(file, 'trans', d.trans, frames, 3);
  const poses = rows(file, 'poses', d.poses, frames, 72);
  let betas: Float64Array | undefined;
  if (d.betas !== undefined) {
    if (!Array.isArray(d.betas) || d.betas.length > 300 || d.betas.some((b) => typeof b !== 'number')) {
      throw new MotionFormatError(file, 'betas', 'an array of at most 300 numbers');
    }
    betas = Float64Array.from(d.betas as number[]);
    requireFinite(file, 'betas', betas);
  }
  const saved = d.meta as MotionMeta | undefined;
  const meta: MotionMeta = saved && typeof saved === 'object' && Array.isArray(saved.steps)
    ? { ...saved, source: file, format: 'json' }
    : { source: file, format: 'json', sourceFps: fps, sourceFrames: frames, units: 'm', upAxis: 'z', steps: [] };
  return { fps, frames, trans, poses, ...(betas ? { betas } : {}), meta };
}
