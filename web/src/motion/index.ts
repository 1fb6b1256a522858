// Motion IO entry points for the browser and the Node CLI: bytes + file name
// in, ReferenceMotion out (format from the extension), and back.
import { readBvh, type BvhReadOptions } from './bvh-retarget';
import { handleCalibration } from './calibration';
import { writeBvh } from './bvh-write';
import { deepMimicFromJson, isDeepMimicJson, readDeepMimic } from './deepmimic';
import { MotionFormatError } from './errors';
import { motionFromJson, parseJsonDocument, writeMotionJson } from './json';
import { readNpz, writeNpz, type NpzWriteOptions } from './npz';
import { READ_EXTENSIONS, type MotionFormat, type ReferenceMotion } from './types';

export * from './types';
export { MotionFormatError } from './errors';

/** Largest file the readers accept (bytes); larger files are rejected before parsing. */
export const MAX_MOTION_FILE_BYTES = 1 << 30;

const extensionOf = (file: string): string | undefined => /\.([a-z0-9]+)$/i.exec(file)?.[1].toLowerCase();

/** The format a file is written in, from its extension (the formats we write). */
export function formatOf(file: string): MotionFormat {
  const ext = extensionOf(file);
  if (ext === 'npz' || ext === 'json' || ext === 'bvh') return ext;
  throw new MotionFormatError(file, '(file name)', 'an extension .npz, .json or .bvh', ext ? `got .${ext}` : 'no extension');
}


function readFormatOf(file: string): (typeof READ_EXTENSIONS)[number] {
  const ext = extensionOf(file);
  const known = READ_EXTENSIONS.find((e) => e === ext);
  if (known) return known;
  throw new MotionFormatError(file, '(file name)', 'an extension .npz, .json, .bvh or .txt (DeepMimic)', ext ? `got .${ext}` : 'no extension');
}

export interface ReadOptions {
  bvh?: BvhReadOptions;
  /**
   * BVH: keep the T-pose frames a take starts with (calibration.ts). Default
   * true, so scripts read files as they did; the CLI and the app pass false
   * unless the user keeps them.
   */
  keepCalibration?: boolean;
}

/**
 * Reads a motion file: .npz (AMASS), .json (ours; one with a top-level
 * "Frames" array is DeepMimic's), .bvh, .txt (DeepMimic).
 */
export function readMotion(bytes: Uint8Array, file: string, options: ReadOptions = {}): ReferenceMotion {
  const format = readFormatOf(file);
  if (bytes.length > MAX_MOTION_FILE_BYTES) throw new MotionFormatError(file, '(file size)', `at most ${MAX_MOTION_FILE_BYTES} bytes`, `got ${bytes.length}`);
  if (format === 'npz') return readNpz(bytes, file);
  const text = new TextDecoder('utf-8').decode(bytes);
  const keep = options.keepCalibration ?? true;
  if (format === 'bvh') return handleCalibration(readBvh(text, file, options.bvh), keep);
  if (format === 'txt') return handleCalibration(readDeepMimic(text, file, options.bvh), keep);
  const doc = parseJsonDocument(text, file);
  return isDeepMimicJson(doc) ? handleCalibration(deepMimicFromJson(doc, file, options.bvh), keep) : motionFromJson(doc, file);
}

export function writeMotion(motion: ReferenceMotion, format: MotionFormat, options: { npz?: NpzWriteOptions } = {}): Uint8Array {
  if (format === 'npz') return writeNpz(motion, options.npz);
  const text = format === 'json' ? writeMotionJson(motion) : writeBvh(motion);
  return new TextEncoder().encode(text);
}
