// The simulated arrays an exported .npz carries beside the AMASS fields
// (sim_qpos, sim_cost, …). Shared by `mocon track` and the browser's tracker
// worker, so both write the same file; no Node APIs here.
import type { PhysicalMotion } from '../tracking/tracker';

export function physicalExtras(m: PhysicalMotion): Record<string, { shape: number[]; data: ArrayLike<number> }> {
  return {
    sim_qpos: { shape: [m.frames, m.nq], data: m.qpos },
    sim_cost: { shape: [m.frames], data: m.cost },
    sim_contacts: { shape: [m.frames, 3], data: m.contacts },
    sim_torques: { shape: [m.frames, 51], data: m.torques },
    sim_failed_frames: { shape: [m.failedFrames.length], data: m.failedFrames },
  };
}
