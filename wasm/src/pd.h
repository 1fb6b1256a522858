// PD control of the character's ball joints (Neural MoCon, Huang et al., CVPR 2022,
// supplementary Sec. 1.4): the torque is
// recomputed from the target orientation and the simulated state at every
// 1/240 s control step, clamped to the joint's force limit (Table 1) and
// applied as joint torque. Allocation-free: it runs inside the sampler.
#ifndef MOCON_PD_H_
#define MOCON_PD_H_

#include <mujoco/mujoco.h>

#include "character.h"

namespace mocon {

// Axis-angle targets (kMovableJoints x 3, local joint frames) to quaternions
// (kMovableJoints x 4, w x y z). Done once per target pose, not per step.
void pd_targets_from_axis_angle(const double* axis_angle, double* quats);

// Writes the PD torques of every movable joint into d->qfrc_applied:
//   tau = clamp(Kp * log(q^-1 q_target) - Kd * (omega - omega_target), +-force_limit)   per axis
// omega_target is target_vel (nv, the reference's qvel layout) or 0 if null.
// Against 0, Kd brakes every fast reference motion: the PD lags it by about
// Kd / Kp = 0.1 s, and a jump's push-off is lost (docs/character.md).
// With mujoco_damps the joints carry damping = Kd, which MuJoCo's Euler
// integrator applies implicitly as -Kd * omega_next; we add Kd * omega back so
// the total stays the clamped PD torque while the damping is unconditionally
// stable (Kd/I is far beyond what an explicit 1/240 s step tolerates). With
// the damping in the mass (armature h * Kd) the torque goes in as it is: the
// same implicit step, M + h Kd, already inside the constraint solve.
// torques (kMovableJoints x 3) receives the clamped PD torques themselves.
void pd_apply(const mjModel* m, mjData* d, const PdJoint* joints, const double* target_quats,
              bool mujoco_damps, double* torques, const double* target_vel = nullptr);

// One 1/240 s control step: PD torques, then `substeps` MuJoCo steps with the
// torque held (as PyBullet holds it over its substeps).
void pd_control_step(const mjModel* m, mjData* d, const PdJoint* joints, const double* target_quats,
                     bool mujoco_damps, int substeps, double* torques, const double* target_vel = nullptr);

}  // namespace mocon

#endif  // MOCON_PD_H_
