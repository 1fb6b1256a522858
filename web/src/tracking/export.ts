// The simulated motion back in SMPL terms, for the motion writers: per frame
// the root translation and 24 local rotations (the character's body frames
// are SMPL's, so qpos quaternions are SMPL rotations; the feet, wrists and
// hands the character does not move stay at rest).
import { writeMotion } from '../motion/index';
import { axisAngleFromQuat } from '../motion/rotation';
import type { MotionFormat, ReferenceMotion } from '../motion/types';
import type { SceneInput } from '../scene/index';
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

/**
 * The simulated arrays an exported .npz carries beside the AMASS fields; in a
 * scene also `sim_scene`, its flat description (docs/scenes.md), so the file
 * says what ground the motion stands on (a dropped mesh included).
 */
export function physicalExtras(m: PhysicalMotion, scene?: SceneInput | null): Record<string, { shape: number[]; data: ArrayLike<number> }> {
  return {
    ...(scene ? { sim_scene: { shape: [scene.description.length], data: scene.description } } : {}),
    sim_qpos: { shape: [m.frames, m.nq], data: m.qpos },
    sim_cost: { shape: [m.frames], data: m.cost },
    sim_contacts: { shape: [m.frames, 3], data: m.contacts },
    sim_torques: { shape: [m.frames, 51], data: m.torques },
    sim_failed_frames: { shape: [m.failedFrames.length], data: m.failedFrames },
  };
}

/**
 * The file of a tracking result, the same from the CLI, the batch command and
 * the browser: the simulated motion; an .npz also holds the simulation arrays
 * (and the scene tracked in).
 */
export function encodeResult(result: PhysicalMotion, ref: TrackingReference, format: MotionFormat, scene?: SceneInput | null): Uint8Array {
  return writeMotion(physicalToReference(result, ref), format, { npz: { extra: physicalExtras(result, scene) } });
}
