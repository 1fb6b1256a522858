#include "cost.h"

#include <cmath>

#include "skeleton.h"

namespace mocon {
namespace {

constexpr double kHeight = 1.65;  // SamCon's balance normaliser, metres

double sq3(const double* a, const double* b) {
  const double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
  return x * x + y * y + z * z;
}

double quat_err2(const double* q_sim, const double* q_ref) {
  double e[3];
  mju_subQuat(e, q_ref, q_sim);
  return e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
}

// SamCon's per-joint weights: hip 0.5, knee 0.3, ankle 0.2, back 0.4, rest 0.3.
double joint_weight(int smpl) {
  switch (smpl) {
    case kLeftHip: case kRightHip: return 0.5;
    case kLeftKnee: case kRightKnee: return 0.3;
    case kLeftAnkle: case kRightAnkle: return 0.2;
    case kSpine1: case kSpine2: case kSpine3: return 0.4;
    default: return 0.3;
  }
}

}  // namespace

CostModel::CostModel(const mjModel* m, const std::array<PdJoint, kMovableJoints>& pd) : pd_(pd) {
  for (int i = 0; i < kMovableJoints; i++) joint_weight_[i] = joint_weight(pd[i].smpl);
  const int ids[kEffectors] = {kLeftAnkle, kRightAnkle, kLeftWrist, kRightWrist};
  for (int e = 0; e < kEffectors; e++) effector_body_[e] = mj_name2id(m, mjOBJ_BODY, kSmplNames[ids[e]]);
  root_body_ = mj_name2id(m, mjOBJ_BODY, kSmplNames[kPelvis]);
  jac_.assign(3 * m->nv, 0.0);
}

void CostModel::Features(const mjModel* m, mjData* d, double* com, double* effector, double* root) const {
  mj_kinematics(m, d);
  mj_comPos(m, d);
  for (int k = 0; k < 3; k++) com[k] = d->subtree_com[3 * root_body_ + k];
  for (int e = 0; e < kEffectors; e++) {
    for (int k = 0; k < 3; k++) effector[3 * e + k] = d->xpos[3 * effector_body_[e] + k];
  }
  for (int k = 0; k < 3; k++) root[k] = d->xpos[3 * root_body_ + k];
}

void CostModel::Reference(const mjModel* m, mjData* scratch, const double* qpos_prev, const double* qpos,
                          const double* qvel, double dt, CostReference* out) const {
  out->qpos.assign(qpos, qpos + m->nq);
  out->qvel.assign(qvel, qvel + m->nv);
  double prev_com[3], eff[3 * kEffectors], root[3];
  mju_copy(scratch->qpos, qpos_prev, m->nq);
  Features(m, scratch, prev_com, eff, root);
  mju_copy(scratch->qpos, qpos, m->nq);
  Features(m, scratch, out->com.data(), out->effector.data(), out->root.data());
  for (int k = 0; k < 3; k++) out->com_vel[k] = (out->com[k] - prev_com[k]) / dt;
}

void CostModel::Feet(const mjData* d, FeetStart* out) const {
  for (int f = 0; f < 2; f++) {
    (*out)[2 * f] = d->xpos[3 * effector_body_[f]];
    (*out)[2 * f + 1] = d->xpos[3 * effector_body_[f] + 1];
  }
}

double CostModel::Score(const mjModel* m, mjData* d, const CostReference& ref, const CostWeights& w, const FeetStart& feet,
                        double* terms) const {
  // pose: sum_j w_j (|dq|^2 + 0.1 |domega|^2) / 17
  double pose = 0;
  for (int i = 0; i < kMovableJoints; i++) {
    const PdJoint& p = pd_[i];
    const double* wv = d->qvel + p.dofadr;
    const double* wr = ref.qvel.data() + p.dofadr;
    const double dw = (wv[0] - wr[0]) * (wv[0] - wr[0]) + (wv[1] - wr[1]) * (wv[1] - wr[1]) +
                      (wv[2] - wr[2]) * (wv[2] - wr[2]);
    pose += joint_weight_[i] * (quat_err2(d->qpos + p.qposadr, ref.qpos.data() + p.qposadr) + 0.1 * dw);
  }
  pose /= kMovableJoints;

  // root: orientation and angular velocity (free joint dofs 3..5, local frame)
  const double root = quat_err2(d->qpos + 3, ref.qpos.data() + 3) + 0.1 * sq3(d->qvel + 3, ref.qvel.data() + 3);

  double com[3], eff[3 * kEffectors], pelvis[3];
  Features(m, d, com, eff, pelvis);

  // centre of mass: position and velocity (velocity through its Jacobian)
  mj_jacSubtreeCom(m, d, jac_.data(), root_body_);
  double com_vel[3];
  mju_mulMatVec(com_vel, jac_.data(), d->qvel, 3, m->nv);
  const double com_term = sq3(com, ref.com.data()) + 0.1 * sq3(com_vel, ref.com_vel.data());

  double effector = 0, balance = 0;
  for (int e = 0; e < kEffectors; e++) {
    const double* ps = eff + 3 * e;
    const double* pr = ref.effector.data() + 3 * e;
    // height, and position relative to the pelvis (so a drifting root does
    // not count twice: the CoM term already holds the global position)
    const double dh = ps[2] - pr[2];
    double rel = 0;
    for (int k = 0; k < 3; k++) {
      const double a = (ps[k] - pelvis[k]) - (pr[k] - ref.root[k]);
      rel += a * a;
    }
    effector += dh * dh + rel;
    // balance: horizontal CoM - effector, sim vs reference
    const double bx = (com[0] - ps[0]) - (ref.com[0] - pr[0]);
    const double by = (com[1] - ps[1]) - (ref.com[1] - pr[1]);
    balance += (bx * bx + by * by) / (kHeight * kHeight);
  }
  effector /= kEffectors;
  balance /= kEffectors;

  // stance: a planted foot should not move over the frame (world frame,
  // horizontal; m^2). Effectors 0 and 1 are the left and right ankle.
  double stance = 0;
  for (int f = 0; f < 2; f++) {
    if (ref.planted[f] == 0) continue;
    const double dx = eff[3 * f] - feet[2 * f], dy = eff[3 * f + 1] - feet[2 * f + 1];
    stance += ref.planted[f] * (dx * dx + dy * dy);
  }

  if (terms) {
    terms[0] = pose;
    terms[1] = root;
    terms[2] = effector;
    terms[3] = balance;
    terms[4] = com_term;
    terms[5] = stance;
  }
  // last in the sum: at weight 0 it adds +0 to a sum of non-negative terms, which leaves its bits as they were
  return w.pose * pose + w.root * root + w.effector * effector + w.balance * balance + w.com * com_term + w.stance * stance;
}

}  // namespace mocon
