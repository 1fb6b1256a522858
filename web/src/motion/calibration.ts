// Calibration frames: many BVH takes (CMU's among them) begin with the actor
// held in a T-pose before the motion starts. A tracker that starts on that
// pose has to leave it in one frame and falls; so the leading T-pose frames
// are found and, unless the caller keeps them, trimmed with a note.
import { fkAll } from './fk';
import { trim } from './process';
import { smplIndex } from './skeleton';
import type { ReferenceMotion } from './types';

const J = (n: string) => smplIndex(n);
// marked pure: a bundle that imports this module without using it leaves them out
const ARMS = /* @__PURE__ */ (() => [
  [J('left_shoulder'), J('left_elbow'), J('left_wrist'), 1],
  [J('right_shoulder'), J('right_elbow'), J('right_wrist'), -1],
] as const)();
const LEGS = /* @__PURE__ */ (() => [[J('left_hip'), J('left_ankle')], [J('right_hip'), J('right_ankle')]] as const)();
/** Arm bones within this angle of level … */
const ARM_LEVEL_DEG = 20;
/** … and of pointing straight out sideways; legs within this angle of straight down. */
const ARM_SIDE_DEG = 35;
const LEG_DOWN_DEG = 20;

function unit(p: Float64Array, a: number, b: number): [number, number, number] {
  const d: [number, number, number] = [p[3 * b] - p[3 * a], p[3 * b + 1] - p[3 * a + 1], p[3 * b + 2] - p[3 * a + 2]];
  const n = Math.hypot(...d) || 1;
  return [d[0] / n, d[1] / n, d[2] / n];
}

/** Whether joint positions (24×3, z-up) form a T-pose: arms level and out to the sides, legs straight down. */
export function isTPose(p: Float64Array): boolean {
  const side = unit(p, J('right_shoulder'), J('left_shoulder'));
  const level = Math.sin((ARM_LEVEL_DEG * Math.PI) / 180), out = Math.cos((ARM_SIDE_DEG * Math.PI) / 180);
  for (const [s, e, w, sign] of ARMS) {
    for (const [a, b] of [[s, e], [e, w]]) {
      const d = unit(p, a, b);
      if (Math.abs(d[2]) > level || sign * (d[0] * side[0] + d[1] * side[1] + d[2] * side[2]) < out) return false;
    }
  }
  const down = Math.cos((LEG_DOWN_DEG * Math.PI) / 180);
  return LEGS.every(([h, a]) => -unit(p, h, a)[2] >= down);
}

/** How many frames at the start hold a T-pose (0 when the motion starts otherwise, or is a T-pose throughout). */
export function calibrationFrames(m: ReferenceMotion): number {
  const pos = fkAll(m);
  let n = 0;
  while (n < m.frames && isTPose(pos.subarray(72 * n, 72 * n + 72))) n++;
  return n === m.frames ? 0 : n;
}

/**
 * Trims the leading T-pose frames (keep: leave them, only say they are
 * there). Records what was found in `meta.calibration`.
 */
export function handleCalibration(m: ReferenceMotion, keep = false): ReferenceMotion {
  const frames = calibrationFrames(m);
  const calibration = { frames, kept: keep || frames === 0 };
  const out = calibration.kept ? m : trim(m, frames, m.frames);
  return { ...out, meta: { ...out.meta, calibration } };
}

/** The note a reader shows about the calibration frames (null: none found). */
export function calibrationNote(m: ReferenceMotion): string | null {
  const c = m.meta.calibration;
  if (!c || c.frames === 0) return null;
  const what = `${c.frames} frame${c.frames === 1 ? '' : 's'} of a T-pose held at the start`;
  return c.kept ? `calibration: ${what}, kept` : `calibration: ${what} trimmed (--keep-calibration keeps ${c.frames === 1 ? 'it' : 'them'})`;
}
