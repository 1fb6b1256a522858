// Motion IO entry points for the browser and the Node CLI: bytes + file name
// in, ReferenceMotion out (format from the extension), and back.
import { readBvh, type BvhReadOptions } from './bvh-retarget';
import { handleCalibration } from './calibration';
import { writeBvh } from './bvh-write';
import { MotionFormatError } from './errors';
import { readMotionJson, writeMotionJson } from './json';
import { readNpz, writeNpz, type NpzWriteOptions } from './npz';
import type { MotionFormat, ReferenceMotion } from './types';

export * from './types';
export { MotionFormatError } from './errors';

/** Largest file the readers accept (bytes); larger files are rejected before parsing. */
export const MAX_MOTION_FILE_BYTES = 1 << 30;

export function formatOf(file: string): MotionFormat {
  const m = /\.([a-z0-9]+)$/i.exec(file);
  const ext = m?.[1].toLowerCase();
  if (ext === 'npz' || ext === 'json' || ext === 'bvh') return ext;
  throw new MotionFormatError(file, '(file name)', 'an extension .npz, .json or .bvh', ext ? `got .${ext}` : 'no extension');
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

export function readMotion(bytes: Uint8Array, file: string, options: ReadOptions = {}): ReferenceMotion {
  const format = formatOf(file);
  if (bytes.length > MAX_MOTION_FILE_BYTES) throw new MotionFormatError(file, '(file size)', `at most ${MAX_MOTION_FILE_BYTES} bytes`, `got ${bytes.length}`);
  if (format === 'npz') return readNpz(bytes, file);
  const text = new TextDecoder('utf-8').decode(bytes);
  return format === 'json' ? readMotionJson(text, file) : handleCalibration(readBvh(text, file, options.bvh), options.keepCalibration ?? true);
}

export function writeMotion(motion: ReferenceMotion, format: MotionFormat, options: { npz?: NpzWriteOptions } = {}): Uint8Array {
  if (format === 'npz') return writeNpz(motion, options.npz);
  const text = format === 'json' ? writeMotionJson(motion) : writeBvh(motion);
  return new TextEncoder().encode(text);
}
