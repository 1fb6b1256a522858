// AMASS-style .npz: `poses` (N×156 SMPL-H, N×72 SMPL, N×66 body; or
// `root_orient` + `pose_body`), `trans` (N×3, metres, z-up), `betas`,
// `mocap_framerate` / `mocap_frame_rate`, `gender`. Zip via fflate.
import { unzipSync, zipSync, type Unzipped } from 'fflate';

import { MotionFormatError, requireFinite } from './errors';
import { readNpy, writeNpy, type NpyArray } from './npy';
import type { MotionMeta, ReferenceMotion } from './types';

const WANTED = ['poses', 'trans', 'betas', 'mocap_framerate', 'mocap_frame_rate', 'gender', 'root_orient', 'pose_body', 'mocon_meta'];
const MAX_ENTRY_BYTES = 1 << 30;

/** The arrays of an .npz archive whose names are in `wanted` (zip via fflate). */
export function readNpzArrays(bytes: Uint8Array, file: string, wanted: readonly string[]): Map<string, NpyArray> {
  let entries: Unzipped;
  try {
    entries = unzipSync(bytes, {
      filter: (f) => {
        if (f.originalSize > MAX_ENTRY_BYTES) throw new MotionFormatError(file, f.name, `an entry of at most ${MAX_ENTRY_BYTES} bytes`, `claims ${f.originalSize}`);
        return wanted.includes(f.name.replace(/\.npy$/, ''));
      },
    });
  } catch (e) {
    if (e instanceof MotionFormatError) throw e;
    throw new MotionFormatError(file, 'zip', 'a complete .npz (zip) archive', (e as Error).message);
  }
  const arrays = new Map<string, NpyArray>();
  for (const [name, data] of Object.entries(entries)) {
    const key = name.replace(/\.npy$/, '');
    arrays.set(key, readNpy(data, file, key));
  }
  return arrays;
}

export function readNpz(bytes: Uint8Array, file: string): ReferenceMotion {
  const arrays = readNpzArrays(bytes, file, WANTED);
  const numeric = (key: string): { shape: number[]; data: Float64Array } => {
    const a = arrays.get(key)!;
    if (!(a.data instanceof Float64Array)) throw new MotionFormatError(file, key, 'a numeric array', `dtype ${a.dtype}`);
    requireFinite(file, key, a.data);
    return { shape: a.shape, data: a.data };
  };

  // Poses: N×(156 | 72 | 66) axis-angle, or root_orient N×3 + pose_body N×63.
  let frames: number;
  const poses = (() => {
    if (arrays.has('poses')) {
      const p = numeric('poses');
      if (p.shape.length !== 2 || ![156, 72, 66, 165].includes(p.shape[1]) || p.shape[0] < 1) {
        throw new MotionFormatError(file, 'poses', 'shape (N, 156) SMPL-H, (N, 72) SMPL, (N, 165) SMPL-X or (N, 66) body with N ≥ 1', `got (${p.shape.join(', ')})`);
      }
      frames = p.shape[0];
      const width = p.shape[1];
      const out = new Float64Array(frames * 72);
      // SMPL-H/X/body: joints 0–21 are SMPL's; the hand joints 22, 23 stay at rest.
      const take = width === 72 ? 72 : 66;
      for (let f = 0; f < frames; f++) out.set(p.data.subarray(f * width, f * width + take), f * 72);
      return out;
    }
    if (arrays.has('root_orient') && arrays.has('pose_body')) {
      const r = numeric('root_orient'), b = numeric('pose_body');
      if (r.shape.length !== 2 || r.shape[1] !== 3) throw new MotionFormatError(file, 'root_orient', 'shape (N, 3)', `got (${r.shape.join(', ')})`);
      if (b.shape.length !== 2 || b.shape[1] !== 63 || b.shape[0] !== r.shape[0]) throw new MotionFormatError(file, 'pose_body', `shape (${r.shape[0]}, 63)`, `got (${b.shape.join(', ')})`);
      frames = r.shape[0];
      const out = new Float64Array(frames * 72);
      for (let f = 0; f < frames; f++) {
        out.set(r.data.subarray(f * 3, f * 3 + 3), f * 72);
        out.set(b.data.subarray(f * 63, f * 63 + 63), f * 72 + 3);
      }
      return out;
    }
    throw new MotionFormatError(file, 'poses', "an array 'poses' (or 'root_orient' + 'pose_body')", `found ${[...arrays.keys()].join(', ') || 'no arrays'}`);
  })();
  frames = poses.length / 72;

  if (!arrays.has('trans')) throw new MotionFormatError(file, 'trans', `an array 'trans' of shape (${frames}, 3)`);
  const t = numeric('trans');
  if (t.shape.length !== 2 || t.shape[0] !== frames || t.shape[1] !== 3) {
    throw new MotionFormatError(file, 'trans', `shape (${frames}, 3)`, `got (${t.shape.join(', ')})`);
  }

  const rateKey = arrays.has('mocap_framerate') ? 'mocap_framerate' : arrays.has('mocap_frame_rate') ? 'mocap_frame_rate' : null;
  if (!rateKey) throw new MotionFormatError(file, 'mocap_framerate', "a frame rate 'mocap_framerate' or 'mocap_frame_rate'");
  const rate = numeric(rateKey);
  const fps = rate.data[0];
  if (rate.data.length !== 1 || !(fps > 0) || fps > 10000) throw new MotionFormatError(file, rateKey, 'one frame rate in (0, 10000] Hz', `got ${rate.data.length} values, first ${fps}`);

  let betas: Float64Array | undefined;
  if (arrays.has('betas')) {
    const b = numeric('betas');
    if (b.shape.length > 2 || b.data.length === 0 || (b.shape.length === 2 && b.shape[0] < 1)) {
      throw new MotionFormatError(file, 'betas', 'shape (K,) or (N, K)', `got (${b.shape.join(', ')})`);
    }
    const k = b.shape.length === 2 ? b.shape[1] : b.data.length;
    betas = b.data.slice(0, k);
  }

  let gender: string | undefined;
  const g = arrays.get('gender');
  if (g) {
    const v = Array.isArray(g.data) ? g.data[0] : undefined;
    if (typeof v !== 'string') throw new MotionFormatError(file, 'gender', 'a string', `dtype ${g.dtype}`);
    gender = v;
  }

  let meta: MotionMeta = {
    source: file, format: 'npz', sourceFps: fps, sourceFrames: frames, units: 'm', upAxis: 'z', steps: [],
    ...(gender !== undefined ? { gender } : {}),
  };
  const saved = arrays.get('mocon_meta');
  if (saved && Array.isArray(saved.data) && saved.data.length === 1) {
    // Our own export keeps the processing history; a broken one is ignored, not trusted.
    try {
      const m = JSON.parse(saved.data[0]) as MotionMeta;
      if (m && Array.isArray(m.steps)) meta = { ...m, source: file, format: 'npz' };
    } catch { /* plain AMASS readers ignore it too */ }
  }
  return { fps, frames, trans: t.data.slice(), poses, ...(betas ? { betas } : {}), meta };
}

export interface NpzWriteOptions {
  /** 'smplh' (156 columns, AMASS layout) or 'smpl' (72). Default: SMPL-H unless the
   *  SMPL hand joints 22/23 carry rotations, which SMPL-H cannot hold. */
  layout?: 'smplh' | 'smpl';
  /** further arrays stored beside the AMASS ones (e.g. the tracker's qpos, costs) */
  extra?: Record<string, { shape: number[]; data: ArrayLike<number> }>;
}

export function writeNpz(motion: ReferenceMotion, options: NpzWriteOptions = {}): Uint8Array {
  const n = motion.frames;
  let handsUsed = false;
  for (let f = 0; f < n && !handsUsed; f++) for (let i = 66; i < 72; i++) if (motion.poses[f * 72 + i] !== 0) { handsUsed = true; break; }
  const layout = options.layout ?? (handsUsed ? 'smpl' : 'smplh');
  const width = layout === 'smplh' ? 156 : 72;
  const poses = new Float64Array(n * width);
  for (let f = 0; f < n; f++) poses.set(motion.poses.subarray(f * 72, f * 72 + (width === 72 ? 72 : 66)), f * width);
  const betas = motion.betas ?? new Float64Array(16);
  const files: Record<string, Uint8Array> = {
    'poses.npy': writeNpy([n, width], poses),
    'trans.npy': writeNpy([n, 3], motion.trans),
    'betas.npy': writeNpy([betas.length], betas),
    'gender.npy': writeNpy([], [motion.meta.gender ?? 'neutral']),
    'mocap_framerate.npy': writeNpy([], [motion.fps]),
    'mocap_frame_rate.npy': writeNpy([], [motion.fps]),
    'mocon_meta.npy': writeNpy([], [JSON.stringify(motion.meta)]),
  };
  for (const [name, a] of Object.entries(options.extra ?? {})) files[`${name}.npy`] = writeNpy(a.shape, a.data);
  return zipSync(files, { level: 6 });
}
