#include "sampler.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>

#include "cmaes.h"
#include "pd.h"
#include "rng.h"
#include "sim.h"
#include "skeleton.h"

namespace mocon {

void state_to_data(const mjModel* m, const double* s, mjData* d) {
  d->time = s[0];
  s += 1;
  mju_copy(d->qpos, s, m->nq);
  s += m->nq;
  mju_copy(d->qvel, s, m->nv);
  s += m->nv;
  mju_copy(d->act, s, m->na);
  s += m->na;
  mju_copy(d->qacc_warmstart, s, m->nv);
}

void data_to_state(const mjModel* m, const mjData* d, double* s) {
  s[0] = d->time;
  s += 1;
  mju_copy(s, d->qpos, m->nq);
  s += m->nq;
  mju_copy(s, d->qvel, m->nv);
  s += m->nv;
  mju_copy(s, d->act, m->na);
  s += m->na;
  mju_copy(s, d->qacc_warmstart, m->nv);
}

namespace {

bool all_finite(const double* v, int n) {
  for (int i = 0; i < n; i++) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

void geoms_of_body(const mjModel* m, const char* body, std::vector<int>* out) {
  const int b = mj_name2id(m, mjOBJ_BODY, body);
  for (int g = 0; g < m->ngeom; g++) {
    if (m->geom_bodyid[g] == b) out->push_back(g);
  }
}

bool contains(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

mjtNum seconds_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

Sampler::Sampler(const Character& ch, int max_starts, int max_keep)
    : max_starts_(max_starts), max_keep_(max_keep), cost_(ch.model, ch.pd) {
  m_ = mj_copyModel(nullptr, ch.model);
  d_ = mj_makeData(m_);
  scratch_ = mj_makeData(m_);
  pd_ = ch.pd;
  mujoco_damps_ = mujoco_damps_joints(ch.options);
  target_velocity_ = ch.options.target_velocity;
  substeps_ = ch.options.substeps;
  state_size_ = 1 + m_->nq + 2 * m_->nv + m_->na;
  step_quats_.assign(kControlStepsPerFrame * kMovableJoints * 4, 0.0);
  start_states_.assign((size_t)max_starts * state_size_, 0.0);
  mean_.assign((size_t)max_starts * 3 * kMovableJoints, 0.0);
  std_.assign((size_t)max_starts * 3 * kMovableJoints, 0.0);
  offset_.assign(3 * kMovableJoints, 0.0);
  targets_.assign(4 * kMovableJoints, 0.0);
  torques_.assign(3 * kMovableJoints, 0.0);
  terms_.assign(kCostTerms, 0.0);
  slots_.assign((size_t)max_keep * record_size(), 0.0);
  order_.assign(max_keep, 0);
  ref_.qpos.assign(m_->nq, 0.0);
  ref_.qvel.assign(m_->nv, 0.0);
  geoms_of_body(m_, kSmplNames[kLeftAnkle], &left_foot_geoms_);
  geoms_of_body(m_, kSmplNames[kRightAnkle], &right_foot_geoms_);
  for (const PdJoint& p : pd_) {
    for (int k = 0; k < 3; k++) {
      lower_.push_back(p.lower[k]);
      upper_.push_back(p.upper[k]);
    }
  }
}

Sampler::~Sampler() {
  mj_deleteData(scratch_);
  mj_deleteData(d_);
  mj_deleteModel(m_);
}

bool Sampler::SetReference(const double* qpos_prev, const double* qpos, const double* qvel, const double* step_quats,
                           std::string* error) {
  if (!all_finite(qpos_prev, m_->nq) || !all_finite(qpos, m_->nq) || !all_finite(qvel, m_->nv) ||
      !all_finite(step_quats, (int)step_quats_.size())) {
    *error = "reference: a value is not finite";
    return false;
  }
  cost_.Reference(m_, scratch_, qpos_prev, qpos, qvel, 1.0 / 30.0, &ref_);
  std::copy(step_quats, step_quats + step_quats_.size(), step_quats_.begin());
  for (size_t q = 0; q < step_quats_.size(); q += 4) mju_normalize4(step_quats_.data() + q);
  return true;
}

bool Sampler::SetStarts(int k, const double* states, const double* mean, const double* std, std::string* error) {
  if (k < 1 || k > max_starts_) {
    *error = "start states: expected 1.." + std::to_string(max_starts_) + ", got " + std::to_string(k);
    return false;
  }
  const int dof = 3 * kMovableJoints;
  for (int i = 0; i < k; i++) {
    if (!all_finite(states + (size_t)i * state_size_, state_size_)) {
      *error = "start state " + std::to_string(i) + " has a value that is not finite";
      return false;
    }
  }
  if (!all_finite(mean, k * dof) || !all_finite(std, k * dof)) {
    *error = "sampling distribution: a mean or standard deviation is not finite";
    return false;
  }
  for (int i = 0; i < k * dof; i++) {
    if (std[i] < 0) {
      *error = "sampling distribution: standard deviation " + std::to_string(i) + " is negative";
      return false;
    }
  }
  starts_ = k;
  std::copy(states, states + (size_t)k * state_size_, start_states_.begin());
  std::copy(mean, mean + k * dof, mean_.begin());
  std::copy(std, std + k * dof, std_.begin());
  return true;
}

void Sampler::SetProfile(SamplerProfile* p) {
  profile_ = p;
  if (p) p->self_pairs.assign((size_t)m_->nbody * m_->nbody, 0);
  mjcb_time = p ? seconds_now : nullptr;
  std::memset(d_->timer, 0, sizeof(d_->timer));
  lap_ = p ? seconds_now() : 0;
}

void Sampler::Lap(double SamplerProfile::*field) {
  if (!profile_) return;
  const double now = seconds_now();
  profile_->*field += now - lap_;
  lap_ = now;
}

void Sampler::CountContacts() {
  for (int c = 0; c < d_->ncon; c++) {
    int b1 = m_->geom_bodyid[d_->contact[c].geom1], b2 = m_->geom_bodyid[d_->contact[c].geom2];
    if (b1 == 0 || b2 == 0) {
      profile_->world_contacts++;
      continue;
    }
    profile_->self_contacts++;
    profile_->self_pairs[(size_t)std::min(b1, b2) * m_->nbody + std::max(b1, b2)]++;
  }
  lap_ = seconds_now();  // not a phase of the sampler
}

double Sampler::Rollout(uint64_t seed, int frame, int sample, double* offset) {
  const int start = sample % starts_;
  const int dof = 3 * kMovableJoints;
  const double* mu = mean_.data() + (size_t)start * dof;
  const double* sd = std_.data() + (size_t)start * dof;
  for (int i = 0; i < dof; i++) {
    const double x = mu[i] + sd[i] * counter_normal(seed, (uint64_t)frame, (uint64_t)sample, (uint64_t)i);
    offset[i] = std::min(std::max(x, lower_[i]), upper_[i]);
  }
  return Simulate(start, offset);
}

double Sampler::Simulate(int start, const double* offset) {
  // offset rotation of each joint, composed on the right of the reference
  double off_quat[4 * kMovableJoints];
  pd_targets_from_axis_angle(offset, off_quat);
  Lap(&SamplerProfile::draw);

  state_to_data(m_, start_states_.data() + (size_t)start * state_size_, d_);
  const int unstable_before = instability_count(d_);
  Lap(&SamplerProfile::load);
  // pd_control_step, with the PD and the stepping timed apart
  for (int step = 0; step < kControlStepsPerFrame; step++) {
    const double* ref = step_quats_.data() + (size_t)step * kMovableJoints * 4;
    for (int j = 0; j < kMovableJoints; j++) mju_mulQuat(targets_.data() + 4 * j, ref + 4 * j, off_quat + 4 * j);
    pd_apply(m_, d_, pd_.data(), targets_.data(), mujoco_damps_, torques_.data(),
             target_velocity_ ? ref_.qvel.data() : nullptr);
    Lap(&SamplerProfile::pd);
    for (int s = 0; s < substeps_; s++) {
      mj_step(m_, d_);
      // mj_step's forward pass posed the start state before integrating: its feet are where the sample started
      if (step == 0 && s == 0) cost_.Feet(d_, &feet_start_);
    }
    Lap(&SamplerProfile::step);
  }
  double cost = std::numeric_limits<double>::infinity();
  if (instability_count(d_) == unstable_before && all_finite(d_->qpos, m_->nq)) {
    cost = cost_.Score(m_, d_, ref_, weights, feet_start_, terms_.data());
  }
  Lap(&SamplerProfile::cost);
  if (profile_) CountContacts();
  return cost;
}

void Sampler::WriteRecord(int sample, int start, double cost, const double* offset, double* rec) {
  rec[0] = sample;
  rec[1] = start;
  rec[2] = cost;
  int left = 0, right = 0, other = 0;
  for (int c = 0; c < d_->ncon; c++) {
    const mjContact& con = d_->contact[c];
    const int g = m_->geom_bodyid[con.geom1] == 0 ? con.geom2 : con.geom1;
    if (m_->geom_bodyid[con.geom1] != 0 && m_->geom_bodyid[con.geom2] != 0) continue;  // self contact
    if (contains(left_foot_geoms_, g)) left++;
    else if (contains(right_foot_geoms_, g)) right++;
    else other++;
  }
  rec[3] = left;
  rec[4] = right;
  rec[5] = other;
  std::copy(offset, offset + 3 * kMovableJoints, rec + kRecordOffset);
  std::copy(torques_.begin(), torques_.end(), rec + kRecordTorques);
  std::copy(terms_.begin(), terms_.end(), rec + kRecordTerms);
  data_to_state(m_, d_, rec + kRecordHeader);
}

int Sampler::Run(uint64_t seed, int frame, int first, int count, int keep, double* costs, double* records) {
  keep = std::min(std::max(keep, 0), max_keep_);
  const size_t rs = record_size();
  // The best `keep` so far: records in slots, their order by cost in
  // order_[0 .. kept). Inserting moves slot numbers, not records (K = 400
  // records of 2.4 kB each would be shifted otherwise).
  int kept = 0;
  Lap(&SamplerProfile::keep);
  for (int i = 0; i < count; i++) {
    const int sample = first + i;
    const double cost = Rollout(seed, frame, sample, offset_.data());
    costs[i] = cost;
    if (keep > 0 && std::isfinite(cost)) {
      // ties keep the lower id
      int pos = kept;
      while (pos > 0 && slots_[order_[pos - 1] * rs + 2] > cost) pos--;
      if (pos < keep) {
        // a new slot while there is room, else the worst one's
        const size_t slot = kept < keep ? (size_t)kept : order_[keep - 1];
        for (int r = std::min(kept, keep - 1); r > pos; r--) order_[r] = order_[r - 1];
        order_[pos] = slot;
        WriteRecord(sample, sample % starts_, cost, offset_.data(), slots_.data() + slot * rs);
        kept = std::min(kept + 1, keep);
      }
    }
    Lap(&SamplerProfile::keep);
  }
  for (int r = 0; r < kept; r++) {
    const double* rec = slots_.data() + order_[r] * rs;
    std::copy(rec, rec + rs, records + r * rs);
  }
  if (profile_) {
    profile_->samples += count;
    for (int t = 0; t < mjNTIMER; t++) profile_->mujoco[t] = d_->timer[t].duration;
  }
  return kept;
}

}  // namespace mocon

namespace mocon {

long Sampler::Optimize(int start, uint64_t seed, int frame, int generations, int population, double sigma0,
                       double* mean, double* std, double* record) {
  const int dof = 3 * kMovableJoints;
  CmaesOptions o;
  o.dim = dof;
  o.population = population;
  o.seed = mix64(seed ^ ((uint64_t)frame << 20) ^ (uint64_t)start);
  const std::vector<double> zero(dof, 0.0);
  Cmaes es(o, zero.data(), sigma0, lower_.data(), upper_.data());
  std::vector<double> xs((size_t)es.population() * dof), fit(es.population());
  for (int g = 0; g < generations; g++) {
    es.Ask(xs.data());
    for (int k = 0; k < es.population(); k++) fit[k] = Simulate(start, xs.data() + (size_t)k * dof);
    es.Tell(fit.data());
  }
  std::copy(es.mean(), es.mean() + dof, mean);
  es.StdDev(std);
  // re-simulate the best so the record holds its end state, torques, contacts
  const double cost = Simulate(start, es.best());
  WriteRecord(-1, start, cost, es.best(), record);
  return es.evaluations() + 1;
}

}  // namespace mocon
