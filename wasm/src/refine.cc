#include "refine.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "skeleton.h"

namespace mocon {

namespace {

double sq3(const double* v) { return v[0] * v[0] + v[1] * v[1] + v[2] * v[2]; }

// H += s J^T J and g += s J^T v for a rows x n Jacobian J (v may be null).
void add_normal(double* H, double* g, const double* J, const double* v, int rows, int n, double s) {
  for (int r = 0; r < rows; r++) {
    const double* row = J + r * n;
    for (int a = 0; a < n; a++) {
      const double ra = s * row[a];
      if (ra == 0) continue;
      double* h = H + a * n;
      for (int b = 0; b < n; b++) h[b] += ra * row[b];
      if (v) g[a] += ra * v[r];
    }
  }
}

}  // namespace

Refiner::Refiner(const Character& ch) {
  m_ = mj_copyModel(nullptr, ch.model);
  d_ = mj_makeData(m_);
  for (int j = 0; j < kSmplJoints; j++) {
    points_[j].body = mj_name2id(m_, mjOBJ_BODY, kSmplNames[j]);
    if (points_[j].body < 0) points_[j].site = mj_name2id(m_, mjOBJ_SITE, kSmplNames[j]);
  }
  feet_[0] = points_[kLeftAnkle].body;
  feet_[1] = points_[kRightAnkle].body;
  contacts_ = contact_points(m_);
  prior_mean_.assign(kPriorDim, 0);
  prior_w_.assign(kPriorDim * kPriorDim, 0);
  pd_ = ch.pd;
}

Refiner::~Refiner() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

bool Refiner::SetPrior(const double* mean, const double* whitening, std::string* error) {
  for (int i = 0; i < kPriorDim; i++) {
    if (!std::isfinite(mean[i])) return *error = "pose prior: mean value " + std::to_string(i) + " is not finite", false;
  }
  for (int i = 0; i < kPriorDim * kPriorDim; i++) {
    if (!std::isfinite(whitening[i])) {
      return *error = "pose prior: whitening value " + std::to_string(i) + " is not finite", false;
    }
  }
  prior_mean_.assign(mean, mean + kPriorDim);
  prior_w_.assign(whitening, whitening + kPriorDim * kPriorDim);
  has_prior_ = true;
  return true;
}

void Refiner::Kinematics(const double* qpos, bool jacobians) {
  mju_copy(d_->qpos, qpos, m_->nq);
  mj_kinematics(m_, d_);
  if (jacobians) mj_comPos(m_, d_);  // cdof and subtree_com, which mj_jac reads
}

void Refiner::JointPosition(int j, double* out) const {
  const Point& p = points_[j];
  mju_copy3(out, p.body >= 0 ? d_->xpos + 3 * p.body : d_->site_xpos + 3 * p.site);
}

void Refiner::JointJacobian(int j, double* jacp) {
  const Point& p = points_[j];
  if (p.body >= 0) {
    mj_jacBody(m_, d_, jacp, nullptr, p.body);
  } else {
    mj_jacSite(m_, d_, jacp, nullptr, p.site);
  }
}

double Refiner::Clearance(const double* x, double* grad) const {
  if (sdf_) return sdf_->value(x, grad);
  grad[0] = grad[1] = 0;
  grad[2] = 1;
  return x[2];  // the flat ground z = 0
}

double Refiner::FrameObjective(int t, const double* qpos, const RefineWeights& w, bool kinetic, double* H, double* g,
                               RefineTerms* sum) {
  const int nv = m_->nv;
  RefineTerms local;
  const bool lin = H != nullptr;
  Kinematics(qpos, lin);
  for (int j = 0; j < kSmplJoints; j++) JointPosition(j, joints_.data() + 3 * j);
  if (lin) {
    std::fill(H, H + nv * nv, 0.0);
    std::fill(g, g + nv, 0.0);
  }
  double* J = jac_.data();
  const double sd2 = kDataScale * kDataScale, sk2 = kKineticScale * kKineticScale;
  const double si2 = kInteractionScale * kInteractionScale;
  double cost = 0;

  // joint positions: data, and the kinetic terms (second differences) this frame is part of
  for (int j = 0; j < kSmplJoints; j++) {
    const double* p = joints_.data() + 3 * j;
    const double* target = target_joints_.data() + 3 * (t * kSmplJoints + j);
    double r[3], v[3];
    mju_sub3(r, p, target);
    local.data += sq3(r) / sd2;
    mju_scl3(v, r, w.data / sd2);
    double alpha = w.data / sd2;
    for (int s = t - 1; kinetic && s <= t + 1; s++) {
      if (s < 1 || s > frames_ - 2) continue;
      double acc[3];
      for (int a = 0; a < 3; a++) {
        const double xm = s - 1 == t ? p[a] : x_[3 * ((s - 1) * kSmplJoints + j) + a];
        const double x0 = s == t ? p[a] : x_[3 * (s * kSmplJoints + j) + a];
        const double xp = s + 1 == t ? p[a] : x_[3 * ((s + 1) * kSmplJoints + j) + a];
        acc[a] = xm - 2 * x0 + xp;
      }
      const double c = s == t ? -2 : 1;
      local.kinetic += sq3(acc) / sk2;
      mju_addToScl3(v, acc, c * w.kinetic / sk2);
      alpha += c * c * w.kinetic / sk2;
    }
    if (lin) {
      JointJacobian(j, J);
      add_normal(H, g, J, nullptr, 3, nv, alpha);
      for (int a = 0; a < nv; a++) g[a] += J[a] * v[0] + J[nv + a] * v[1] + J[2 * nv + a] * v[2];
    }
  }

  // body orientations (data): rotation vector of R R_input^T, world frame
  const double lever2 = kRotationLever * kRotationLever / sd2;
  for (int b = 1; b < m_->nbody; b++) {
    double conj[4], qd[4], e[3];
    mju_negQuat(conj, target_quats_.data() + 4 * (t * m_->nbody + b));
    mju_mulQuat(qd, d_->xquat + 4 * b, conj);
    mju_quat2Vel(e, qd, 1);
    local.data += lever2 * sq3(e);
    if (lin && w.data > 0) {
      mj_jacBody(m_, d_, nullptr, J, b);
      add_normal(H, g, J, e, 3, nv, w.data * lever2);
    }
  }

  // pose prior on the movable joints' axis-angle
  if (has_prior_) {
    double a[kPriorDim], z[kPriorDim];
    for (int i = 0; i < kMovableJoints; i++) mju_quat2Vel(a + 3 * i, qpos + pd_[i].qposadr, 1);
    for (int i = 0; i < kPriorDim; i++) a[i] -= prior_mean_[i];
    mju_mulMatVec(z, prior_w_.data(), a, kPriorDim, kPriorDim);
    local.prior += mju_dot(z, z, kPriorDim);
    if (lin && w.prior > 0) {
      // d(axis-angle)/d(local angular displacement), 3 x 3 per joint, by
      // central differences of MuJoCo's own quaternion integration
      double* Jz = jac2_.data();  // kPriorDim x nv
      std::fill(Jz, Jz + kPriorDim * nv, 0.0);
      const double h = 1e-6;
      for (int i = 0; i < kMovableJoints; i++) {
        for (int k = 0; k < 3; k++) {
          double qp[4], qm[4], ap[3], am[3], dir[3] = {0, 0, 0};
          dir[k] = 1;
          mju_copy4(qp, qpos + pd_[i].qposadr);
          mju_copy4(qm, qp);
          mju_quatIntegrate(qp, dir, h);
          mju_quatIntegrate(qm, dir, -h);
          mju_quat2Vel(ap, qp, 1);
          mju_quat2Vel(am, qm, 1);
          const int col = pd_[i].dofadr + k;
          for (int r = 0; r < kPriorDim; r++) {
            const double* wr = prior_w_.data() + r * kPriorDim + 3 * i;
            Jz[r * nv + col] = (wr[0] * (ap[0] - am[0]) + wr[1] * (ap[1] - am[1]) + wr[2] * (ap[2] - am[2])) / (2 * h);
          }
        }
      }
      add_normal(H, g, Jz, z, kPriorDim, nv, w.prior);
    }
  }
  cost += w.data * local.data + w.prior * local.prior + w.kinetic * local.kinetic;

  // interaction: penetration of every contact point, and contact of planted feet
  struct Low {
    double c = INFINITY, x[3], grad[3];
    int body = 0;
  } low[2];
  double interaction = 0;
  double* row = step_.data();
  auto add_row = [&](const double* x, const double* grad, int body, double c) {
    mj_jac(m_, d_, J, nullptr, x, body);
    for (int a = 0; a < nv; a++) row[a] = grad[0] * J[a] + grad[1] * J[nv + a] + grad[2] * J[2 * nv + a];
    add_normal(H, g, row, &c, 1, nv, w.interaction / si2);
  };
  for (const ContactPoint& p : contacts_) {
    double x[3], grad[3];
    contact_point_world(d_, p, x);
    const double c = Clearance(x, grad) - p.radius;
    for (int f = 0; f < 2; f++) {
      if (p.body == feet_[f] && c < low[f].c) {
        low[f].c = c;
        mju_copy3(low[f].x, x);
        mju_copy3(low[f].grad, grad);
        low[f].body = p.body;
      }
    }
    if (c >= 0) continue;
    interaction += c * c / si2;
    if (lin && w.interaction > 0) add_row(x, grad, p.body, c);
  }
  for (int f = 0; f < 2; f++) {
    if (!planted_[2 * t + f] || !std::isfinite(low[f].c)) continue;
    interaction += low[f].c * low[f].c / si2;
    if (lin && w.interaction > 0) add_row(low[f].x, low[f].grad, low[f].body, low[f].c);
  }
  sum->data += local.data;
  sum->prior += local.prior;
  sum->kinetic += local.kinetic;
  sum->interaction += interaction;
  return cost + w.interaction * interaction;
}

RefineTerms Refiner::Totals(const RefineWeights& w) {
  RefineTerms sum;
  for (int t = 0; t < frames_; t++) FrameObjective(t, q_.data() + t * m_->nq, w, false, nullptr, nullptr, &sum);
  for (int s = 1; s + 1 < frames_; s++) {
    for (int i = 0; i < 3 * kSmplJoints; i++) {
      const double acc = x_[3 * kSmplJoints * (s - 1) + i] - 2 * x_[3 * kSmplJoints * s + i] + x_[3 * kSmplJoints * (s + 1) + i];
      sum.kinetic += acc * acc / (kKineticScale * kKineticScale);
    }
  }
  sum.total = w.data * sum.data + w.prior * sum.prior + w.kinetic * sum.kinetic + w.interaction * sum.interaction;
  return sum;
}

void Refiner::ContactFlags(const std::vector<double>& input_clearance) {
  planted_.assign(2 * frames_, 0);
  const int feet_points[2][2] = {{kLeftAnkle, kLeftFoot}, {kRightAnkle, kRightFoot}};
  for (int t = 0; t < frames_; t++) {
    const int a = std::max(t - 1, 0), b = std::min(t + 1, frames_ - 1);
    for (int f = 0; f < 2; f++) {
      double speed = b > a ? INFINITY : 0;
      for (int j : feet_points[f]) {
        if (b == a) break;
        double d[3];
        mju_sub3(d, target_joints_.data() + 3 * (b * kSmplJoints + j), target_joints_.data() + 3 * (a * kSmplJoints + j));
        speed = std::fmin(speed, mju_norm3(d) * fps_ / (b - a));
      }
      const double c = input_clearance[3 * t + f];
      planted_[2 * t + f] = speed < kContactSpeed && c < kContactBand && c - input_clearance[3 * t + 2] < kContactLowest;
    }
  }
}

void Refiner::Step(int t, const RefineWeights& w) {
  const int nv = m_->nv, nq = m_->nq;
  double* q = q_.data() + t * nq;
  RefineTerms scratch;
  const double before = FrameObjective(t, q, w, true, hess_.data(), grad_.data(), &scratch);
  // Levenberg-style floor on the diagonal: keeps directions the active terms
  // do not see (none, with the orientation data) from taking huge steps
  double trace = 0;
  for (int a = 0; a < nv; a++) trace += hess_[a * nv + a];
  for (int a = 0; a < nv; a++) hess_[a * nv + a] += 1e-6 * hess_[a * nv + a] + 1e-9 * trace / nv + 1e-12;
  mju_cholFactor(hess_.data(), nv, 1e-15);
  mju_cholSolve(step_.data(), hess_.data(), grad_.data(), nv);
  for (int a = 0; a < nv; a++) step_[a] = -step_[a];
  for (double alpha = 1; alpha > 1.0 / 64; alpha *= 0.5) {
    mju_copy(trial_.data(), q, nq);
    mj_integratePos(m_, trial_.data(), step_.data(), alpha);
    if (FrameObjective(t, trial_.data(), w, true, nullptr, nullptr, &scratch) < before) {
      mju_copy(q, trial_.data(), nq);
      mju_copy(x_.data() + 3 * kSmplJoints * t, joints_.data(), 3 * kSmplJoints);
      return;
    }
  }
}

bool Refiner::Run(const double* qpos, int frames, double fps, const std::vector<RefineWeights>& stages, const Sdf* sdf,
                  double* out, std::vector<RefineTerms>* report, std::string* error) {
  const int nq = m_->nq, nv = m_->nv, nb = m_->nbody;
  if (frames < 1 || frames > 1000000) return *error = "refine: frames must be 1..1000000, got " + std::to_string(frames), false;
  if (!(std::isfinite(fps) && fps > 0)) return *error = "refine: fps must be a positive number", false;
  if (stages.empty() || stages.size() > 16) return *error = "refine: 1..16 stages expected", false;
  for (size_t s = 0; s < stages.size(); s++) {
    const RefineWeights& w = stages[s];
    const std::string which = "refine: stage " + std::to_string(s + 1) + " ";
    for (double v : {w.data, w.prior, w.kinetic, w.interaction}) {
      if (!(std::isfinite(v) && v >= 0)) return *error = which + "has a weight that is negative or not finite", false;
    }
    if (w.sweeps < 0 || w.sweeps > 1000) return *error = which + "sweeps must be 0..1000", false;
    if (w.prior > 0 && !has_prior_) return *error = which + "has a pose prior weight but no pose prior is set", false;
  }
  for (long i = 0; i < (long)frames * nq; i++) {
    if (!std::isfinite(qpos[i])) {
      return *error = "refine: qpos of frame " + std::to_string(i / nq) + " value " + std::to_string(i % nq) +
                      " is not finite", false;
    }
  }
  frames_ = frames;
  fps_ = fps;
  sdf_ = sdf;
  q_.assign(qpos, qpos + (long)frames * nq);
  // quaternions: root (qpos 3..7) and every ball joint, normalised
  for (int t = 0; t < frames; t++) {
    for (int k = -1; k < kMovableJoints; k++) {
      const int adr = k < 0 ? 3 : pd_[k].qposadr;
      if (mju_normalize4(q_.data() + t * nq + adr) < 1e-9) {
        return *error = "refine: frame " + std::to_string(t) + " has a zero quaternion at qpos " + std::to_string(adr),
               false;
      }
    }
  }
  joints_.assign(3 * kSmplJoints, 0);
  jac_.assign(3 * nv, 0);
  jac2_.assign(kPriorDim * nv, 0);
  hess_.assign(nv * nv, 0);
  grad_.assign(nv, 0);
  step_.assign(nv, 0);
  trial_.assign(nq, 0);
  target_joints_.assign(3 * kSmplJoints * frames, 0);
  target_quats_.assign(4 * nb * frames, 0);
  // per frame: each foot's clearance, then the body's (index 2)
  std::vector<double> clearance(3 * frames, INFINITY);
  for (int t = 0; t < frames; t++) {
    Kinematics(q_.data() + t * nq, false);
    for (int j = 0; j < kSmplJoints; j++) JointPosition(j, target_joints_.data() + 3 * (t * kSmplJoints + j));
    mju_copy(target_quats_.data() + 4 * nb * t, d_->xquat, 4 * nb);
    for (const ContactPoint& p : contacts_) {
      double x[3], grad[3];
      contact_point_world(d_, p, x);
      const double c = Clearance(x, grad) - p.radius;
      for (int f = 0; f < 2; f++) {
        if (p.body == feet_[f]) clearance[3 * t + f] = std::fmin(clearance[3 * t + f], c);
      }
      clearance[3 * t + 2] = std::fmin(clearance[3 * t + 2], c);
    }
  }
  x_ = target_joints_;
  ContactFlags(clearance);

  report->clear();
  for (const RefineWeights& w : stages) {
    RefineTerms now = Totals(w);
    int sweeps = 0;
    while (sweeps < w.sweeps) {
      const bool forward = sweeps % 2 == 0;
      for (int i = 0; i < frames; i++) Step(forward ? i : frames - 1 - i, w);
      sweeps++;
      const RefineTerms next = Totals(w);
      const bool done = now.total - next.total <= 1e-6 * now.total;
      now = next;
      if (done) break;
    }
    now.sweeps = sweeps;
    report->push_back(now);
  }
  mju_copy(out, q_.data(), frames * nq);
  return true;
}

}  // namespace mocon
