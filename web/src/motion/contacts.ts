// Contacts kept through retargeting. Copying joint rotations onto a body with
// other bone lengths moves its feet: a planted foot of the source slides,
// floats or sinks on the SMPL body. The source's contacts (a foot point low
// and still, per joint) are found on the source's own joints; the retargeted
// root is then moved horizontally, frame by frame, so that each planted foot
// point stays where it landed.
import { footContacts, SKATING_HEIGHT } from '../metrics/plausibility';
import { SMPL_FOOT_JOINTS } from '../metrics/motion';

/**
 * Per frame and foot joint (SMPL_FOOT_JOINTS order), 1 when the joint is in
 * contact: slower than the metrics' contact speed and within the skating
 * height of its own lowest point over the clip. `pos`: frames × 24 × 3, z-up, m.
 */
export function jointContacts(pos: Float64Array, frames: number, fps: number): Uint8Array {
  const F = SMPL_FOOT_JOINTS.length;
  const flags = new Uint8Array(frames * F);
  if (frames < 2) return flags;
  SMPL_FOOT_JOINTS.forEach((j, k) => {
    const joint = new Float64Array(frames * 3);
    for (let t = 0; t < frames; t++) joint.set(pos.subarray(72 * t + 3 * j, 72 * t + 3 * j + 3), 3 * t);
    if (!joint.every(Number.isFinite)) return; // a joint the source lacks has no contacts
    const still = footContacts({ fps, frames, joints: joint }, { footJoints: [0] });
    let low = Infinity;
    for (let t = 0; t < frames; t++) low = Math.min(low, joint[3 * t + 2]);
    for (let t = 0; t < frames; t++) flags[t * F + k] = still[t] && joint[3 * t + 2] - low < SKATING_HEIGHT ? 1 : 0;
  });
  return flags;
}

/** Mean horizontal speed (m/s) of foot joints over the frames `flags` marks them in contact; null when none is. */
export function contactSliding(pos: Float64Array, frames: number, fps: number, flags: Uint8Array): number | null {
  let sum = 0, n = 0;
  SMPL_FOOT_JOINTS.forEach((j, k) => {
    for (let t = 0; t + 1 < frames; t++) {
      if (!flags[t * SMPL_FOOT_JOINTS.length + k] || !flags[(t + 1) * SMPL_FOOT_JOINTS.length + k]) continue;
      const a = 72 * t + 3 * j, b = a + 72;
      sum += Math.hypot(pos[b] - pos[a], pos[b + 1] - pos[a + 1]) * fps;
      n++;
    }
  });
  return n ? sum / n : null;
}

/**
 * Horizontal root offsets (frames × 2, m) that keep the contacts of `flags`
 * on the converted joints `pos`: each planted joint stays where it landed;
 * the offset carries on from contact to contact, is held in between, and
 * never steps (the planted joints are anchored anew whenever one lands or
 * lifts). Heights are left alone: a vertical pull onto each joint's planted
 * height was tried and raised floating on Boxing_Toes and 01_03
 * (docs/motion.md).
 */
export function contactOffsets(pos: Float64Array, frames: number, flags: Uint8Array): Float64Array {
  const F = SMPL_FOOT_JOINTS.length;
  const out = new Float64Array(frames * 2);
  const anchor: [number, number][] = SMPL_FOOT_JOINTS.map(() => [0, 0]);
  let ox = 0, oy = 0, lastSet = -1;
  for (let t = 0; t < frames; t++) {
    let set = 0;
    SMPL_FOOT_JOINTS.forEach((_, k) => { if (flags[t * F + k]) set |= 1 << k; });
    const reanchor = set !== lastSet;
    lastSet = set;
    let sx = 0, sy = 0, n = 0;
    SMPL_FOOT_JOINTS.forEach((j, k) => {
      if (!(set & (1 << k))) return;
      const x = pos[72 * t + 3 * j], y = pos[72 * t + 3 * j + 1];
      if (reanchor) anchor[k] = [x + ox, y + oy];
      sx += anchor[k][0] - x; sy += anchor[k][1] - y;
      n++;
    });
    if (n) { ox = sx / n; oy = sy / n; }
    out[2 * t] = ox; out[2 * t + 1] = oy;
  }
  return out;
}
