// The app's built-in demo motion: a standing boxing stretch of Boxing_Toes.bvh
// (Debian assimp-testmodels, fetched by scripts/fetch-motion-data.sh),
// retargeted to SMPL, ground-aligned, facing-normalised, resampled to 30 Hz.
import { readBvh } from './bvh-retarget';
import { alignGround, normalizeFacing, resample, trim } from './process';
import type { ReferenceMotion } from './types';

export const DEMO_FILE = 'Boxing_Toes.bvh';
/** Source frames [start, end) at 100 Hz: 2.0 s … 17.0 s, standing and boxing (he falls after ~22 s). */
export const DEMO_FRAMES = { start: 200, end: 1700 } as const;

export function demoMotion(bvhText: string, file = DEMO_FILE): ReferenceMotion {
  const full = readBvh(bvhText, file);
  return resample(normalizeFacing(alignGround(trim(full, DEMO_FRAMES.start, DEMO_FRAMES.end))));
}
