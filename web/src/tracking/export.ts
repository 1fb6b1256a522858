// The simulated motion back in SMPL terms, for the motion writers: per frame
// the root translation and 24 local rotations (the character's body frames
// are SMPL's, so qpos quaternions are SMPL rotations; the feet, wrists and
// hands the character does not move stay at rest).
import { axisAngleFromQuat } from '../motion/rotation';
import type { ReferenceMotion } from '../motion/types';
import type { TrackingReference } from './reference';
import type { PhysicalMotion } from './tracker';

export function physicalToReference(m: PhysicalMotion, ref: TrackingReference): ReferenceMotion {
  const { nq } = m;
  const poses = new Float64Array(m.frames * 72);
  const trans = new Float64Array(m.frames * 3);
  const [px, py, pz] = ref.pelvisRest;
  for (let f = 0; f < m.frames; f++) {
    const q = m.qpos.subarray(f * nq, (f + 1) * nq);
    trans[3 * f] = q[0] - px;
    trans[3 * f + 1] = q[1] - py;
    trans[3 * f + 2] = q[2] - pz;
    const put = (smpl: number, adr: number): void => {
      poses.set(axisAngleFromQuat([q[adr], q[adr + 1], q[adr + 2], q[adr + 3]]), 72 * f + 3 * smpl);
    };
    put(0, 3);
    for (const j of ref.description.joints) put(j.smpl, j.qposadr);
  }
  const src = ref.motion.meta;
  return {
    fps: m.fps,
    frames: m.frames,
    trans,
    poses,
    meta: {
      ...src,
      // the simulated floor is z = 0; the reference was lifted by groundShift to stand on it
      steps: [...src.steps, { op: 'trim', start: m.first, end: m.first + m.frames, fromFrames: ref.frames }, { op: 'ground', offset: [0, 0, ref.groundShift] }],
      warnings: [...(src.warnings ?? []), ...(m.success ? [] : [`physics tracking failed at frames ${m.failedFrames.join(', ') || '(cancelled)'}`])],
    },
  };
}
