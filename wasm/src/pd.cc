#include "pd.h"

#include <cmath>

namespace mocon {

void pd_targets_from_axis_angle(const double* axis_angle, double* quats) {
  for (int i = 0; i < kMovableJoints; i++) {
    const double* v = axis_angle + 3 * i;
    double* q = quats + 4 * i;
    const double angle = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (angle < 1e-12) {
      q[0] = 1;
      q[1] = q[2] = q[3] = 0;
      continue;
    }
    const double axis[3] = {v[0] / angle, v[1] / angle, v[2] / angle};
    mju_axisAngle2Quat(q, axis, angle);
  }
}

void pd_apply(const mjModel* m, mjData* d, const PdJoint* joints, const double* target_quats,
              bool mujoco_damps, double* torques, const double* target_vel) {
  (void)m;
  for (int i = 0; i < kMovableJoints; i++) {
    const PdJoint& p = joints[i];
    double err[3];
    // err = log(q^-1 * q_target), shortest way round, in the joint's frame
    // (the frame MuJoCo uses for a ball joint's qvel and qfrc)
    mju_subQuat(err, target_quats + 4 * i, d->qpos + p.qposadr);
    const double* omega = d->qvel + p.dofadr;
    double* tau = d->qfrc_applied + p.dofadr;
    for (int k = 0; k < 3; k++) {
      double t = p.kp * err[k] - p.kd * (omega[k] - (target_vel ? target_vel[p.dofadr + k] : 0.0));
      t = t > p.force_limit ? p.force_limit : (t < -p.force_limit ? -p.force_limit : t);
      torques[3 * i + k] = t;
      tau[k] = mujoco_damps ? t + p.kd * omega[k] : t;
    }
  }
}

void pd_control_step(const mjModel* m, mjData* d, const PdJoint* joints, const double* target_quats,
                     bool mujoco_damps, int substeps, double* torques, const double* target_vel) {
  pd_apply(m, d, joints, target_quats, mujoco_damps, torques, target_vel);
  for (int s = 0; s < substeps; s++) mj_step(m, d);
}

}  // namespace mocon
