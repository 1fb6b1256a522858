// Motions onto the scene presets, made from real data (CMU 01_01, two-footed
// forward jumps of about 1 m, in Debian's assimp-testmodels): the tests and
// the terrain evaluation use them. Documented in docs/scenes.md.
import { readBvh } from '../motion/bvh-retarget';
import { normalizeFacing, resample, trim } from '../motion/process';
import type { ReferenceMotion } from '../motion/types';
import { BOX, STAIRS } from './presets';

/** Frames at 30 Hz of 01_01 with the jumps used here: standing, a jump (take-off 3.40 s, landing 3.95 s), standing. */
export const JUMP_FRAMES = { start: 75, end: 141 };
const TAKE_OFF = 3.45;
const LANDING = 3.95;

function smoothstep(x: number): number {
  const t = Math.min(1, Math.max(0, x));
  return t * t * (3 - 2 * t);
}

/**
 * 01_01 turned to face +x, its pelvis at x = y = 0 at the file's first frame
 * (so the jumps go along +x: feet at x ≈ 0.66 m before the first jump and
 * ≈ 1.66 m after it), and `rise(t)` metres added to the root height.
 */
function jumpsAlongX(bvhText: string, rise: (t: number) => number, frames = JUMP_FRAMES): ReferenceMotion {
  const full = normalizeFacing(resample(readBvh(bvhText, '01_01.bvh'), 30), 0);
  const trans = full.trans.slice();
  const [x0, y0] = [trans[0], trans[1]];
  for (let f = 0; f < full.frames; f++) {
    trans[3 * f] -= x0;
    trans[3 * f + 1] -= y0;
    trans[3 * f + 2] += rise(f / 30);
  }
  return trim({ ...full, trans }, frames.start, frames.end);
}

/** The first jump of 01_01 lands on the box preset: the root rises by the box height (smoothstep) during the flight. */
export function jumpOntoBox(bvhText: string): ReferenceMotion {
  return jumpsAlongX(bvhText, (t) => BOX.height * smoothstep((t - TAKE_OFF) / (LANDING - TAKE_OFF)));
}

/**
 * Two jumps up the stairs preset: the first lands on step 3 (x ≈ 1.66 m,
 * 0.45 m up), the second on the landing (x ≈ 2.7 m, 0.6 m up); the root rises
 * by those heights during each flight (the second jump's flight is 4.9–5.45 s).
 */
export function jumpsUpStairs(bvhText: string): ReferenceMotion {
  const step3 = 3 * STAIRS.rise;
  const landing = STAIRS.steps * STAIRS.rise;
  return jumpsAlongX(
    bvhText,
    (t) => step3 * smoothstep((t - TAKE_OFF) / (LANDING - TAKE_OFF)) + (landing - step3) * smoothstep((t - 4.9) / 0.55),
    { start: JUMP_FRAMES.start, end: 180 },
  );
}
