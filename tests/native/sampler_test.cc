// Native tests of the sampler: repeatability, split invariance, bad input.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mocon.h"

namespace {

const double* no_target_velocity() {
  static std::vector<double> o(MC_OPT_COUNT);
  mc_character_default_options(o.data());
  o[MC_OPT_TARGET_VELOCITY] = 0;
  return o.data();
}

struct Fixture {
  mc_character* ch;
  mc_sim* sim;
  mc_sampler* s;
  std::vector<double> state, qpos, qvel, quats, mean, sd;
  explicit Fixture(const double* options = nullptr)
      : ch(mc_character_build(nullptr, 0, options)), sim(mc_sim_from_character(ch)), s(mc_sampler_create(ch, 4, 8)) {
    int dims[MC_DIMS_COUNT];
    mc_sim_dims(sim, dims);
    state.resize(dims[MC_DIM_STATE]);
    mc_sim_get_state(sim, state.data());
    qpos.assign(state.begin() + 1, state.begin() + 1 + dims[MC_DIM_NQ]);
    qvel.assign(dims[MC_DIM_NV], 0.0);
    quats.assign(8 * 17 * 4, 0.0);
    for (size_t q = 0; q < quats.size(); q += 4) quats[q] = 1;
    mean.assign(51, 0.0);
    sd.assign(51, 0.1);
    EXPECT_EQ(mc_sampler_set_reference(s, qpos.data(), qpos.data(), qvel.data(), quats.data()), 0);
    EXPECT_EQ(mc_sampler_set_starts(s, 1, state.data(), mean.data(), sd.data()), 0);
  }
  ~Fixture() {
    mc_sampler_free(s);
    mc_sim_free(sim);
    mc_character_free(ch);
  }
  std::vector<double> costs(int seed, int first, int count) {
    std::vector<double> c(count);
    EXPECT_GE(mc_sampler_run(s, seed, 1, first, count, 0, c.data(), nullptr), 0) << mc_last_error();
    return c;
  }
};

TEST(Sampler, SameSampleTwiceGivesTheSameCost) {
  Fixture f;
  const std::vector<double> a = f.costs(7, 13, 1);
  const std::vector<double> b = f.costs(7, 13, 1);
  EXPECT_EQ(a, b);
  EXPECT_TRUE(std::isfinite(a[0]));
}

TEST(Sampler, PdTargetVelocityIsTheReferenceVelocityUnlessSwitchedOff) {
  Fixture with, without(no_target_velocity());
  EXPECT_EQ(with.costs(5, 0, 8), without.costs(5, 0, 8));  // the reference stands still: no difference
  for (Fixture* f : {&with, &without}) {
    f->qvel[6 + 9] = 3.0;  // the reference's left knee flexes at 3 rad/s
    ASSERT_EQ(mc_sampler_set_reference(f->s, f->qpos.data(), f->qpos.data(), f->qvel.data(), f->quats.data()), 0);
  }
  const std::vector<double> a = with.costs(5, 0, 8), b = without.costs(5, 0, 8);
  for (int i = 0; i < 8; i++) EXPECT_NE(a[i], b[i]) << i;
}

TEST(Sampler, CostsDoNotDependOnHowSamplesAreSplit) {
  Fixture f;
  const std::vector<double> whole = f.costs(3, 0, 40);
  std::vector<double> parts = f.costs(3, 0, 17);
  const std::vector<double> rest = f.costs(3, 17, 23);
  parts.insert(parts.end(), rest.begin(), rest.end());
  EXPECT_EQ(whole, parts);
  EXPECT_NE(f.costs(4, 0, 40), whole);  // another seed, other samples
}

TEST(Sampler, KeepsTheBestSamplesInOrder) {
  Fixture f;
  std::vector<double> c(50);
  const int rs = mc_sampler_record_size(f.s);
  std::vector<double> rec(8 * rs);
  ASSERT_EQ(mc_sampler_run(f.s, 5, 1, 0, 50, 8, c.data(), rec.data()), 8);
  std::vector<double> sorted = c;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 8; i++) {
    EXPECT_EQ(rec[i * rs + 2], sorted[i]);
    EXPECT_EQ(c[(int)rec[i * rs]], rec[i * rs + 2]);  // the id points at its cost
  }
}

TEST(Sampler, NonFiniteStartStateIsRejectedNotSimulated) {
  Fixture f;
  std::vector<double> bad = f.state;
  bad[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(mc_sampler_set_starts(f.s, 1, bad.data(), f.mean.data(), f.sd.data()), -1);
  EXPECT_NE(std::string(mc_last_error()).find("start state 0"), std::string::npos) << mc_last_error();
  std::vector<double> neg = f.sd;
  neg[3] = -1;
  EXPECT_EQ(mc_sampler_set_starts(f.s, 1, f.state.data(), f.mean.data(), neg.data()), -1);
  EXPECT_EQ(mc_sampler_set_starts(f.s, 5, f.state.data(), f.mean.data(), f.sd.data()), -1);  // > max_starts
  // the previous starts are still in place
  EXPECT_TRUE(std::isfinite(f.costs(1, 0, 1)[0]));
}

// Horizontal positions (x, y) of the left and right ankle bodies in a state.
std::vector<double> ankles_xy(mc_sim* sim, const double* state) {
  int dims[MC_DIMS_COUNT];
  mc_sim_dims(sim, dims);
  EXPECT_EQ(mc_sim_set_state(sim, state), 0);
  std::vector<double> poses(dims[MC_DIM_NBODY] * MC_BODY_POSE);
  mc_sim_body_poses(sim, poses.data());
  std::vector<double> out;
  for (const char* name : {"left_ankle", "right_ankle"}) {
    int b = -1;
    for (int i = 0; i < dims[MC_DIM_NBODY]; i++) {
      if (std::string(mc_sim_body_name(sim, i)) == name) b = i;
    }
    EXPECT_GE(b, 0) << name;
    out.push_back(poses[b * MC_BODY_POSE]);
    out.push_back(poses[b * MC_BODY_POSE + 1]);
  }
  return out;
}

TEST(Sampler, StanceTermIsTheSlipOfThePlantedFeetAndOffLeavesTheCost) {
  Fixture f;
  // a start state that moves: the body drifts sideways at 0.5 m/s, so the feet slip
  int dims[MC_DIMS_COUNT];
  mc_sim_dims(f.sim, dims);
  f.state[1 + dims[MC_DIM_NQ] + 0] = 0.5;
  ASSERT_EQ(mc_sampler_set_starts(f.s, 1, f.state.data(), f.mean.data(), f.sd.data()), 0);
  std::vector<double> w = {2, 30, 20, 50, 20, 0};
  mc_sampler_set_weights(f.s, w.data());
  const std::vector<double> off = f.costs(9, 0, 6);
  mc_sampler_set_planted(f.s, 1, 1);
  EXPECT_EQ(f.costs(9, 0, 6), off);  // weight 0: the same bits whatever is planted

  w[MC_COST_STANCE] = 1000;
  mc_sampler_set_weights(f.s, w.data());
  const int rs = mc_sampler_record_size(f.s);
  std::vector<double> c(6), rec(6 * rs);
  for (int left = 0; left <= 1; left++) {
    mc_sampler_set_planted(f.s, left, 1);
    ASSERT_EQ(mc_sampler_run(f.s, 9, 1, 0, 6, 6, c.data(), rec.data()), 6) << mc_last_error();
    const std::vector<double> start = ankles_xy(f.sim, f.state.data());
    for (int i = 0; i < 6; i++) {
      const double* r = rec.data() + i * rs;
      const std::vector<double> end = ankles_xy(f.sim, r + MC_RECORD_STATE);
      double slip = 0;
      for (int foot = 1 - left; foot < 2; foot++) {
        slip += std::pow(end[2 * foot] - start[2 * foot], 2) + std::pow(end[2 * foot + 1] - start[2 * foot + 1], 2);
      }
      const double* t = r + MC_RECORD_TERMS;
      EXPECT_NEAR(t[MC_COST_STANCE], slip, 1e-12) << "sample " << i << ", left planted " << left;
      EXPECT_GT(t[MC_COST_STANCE], 1e-6);  // it did slip
      double base = 0;
      for (int k = 0; k < MC_COST_STANCE; k++) base += w[k] * t[k];
      EXPECT_NEAR(r[MC_RECORD_COST], base + 1000 * t[MC_COST_STANCE], 1e-9 * r[MC_RECORD_COST]);
    }
  }
}

}  // namespace

namespace {

TEST(Sampler, CmaesOnTheTrackingCostConvergesTowardsTheOptimum) {
  // From the rest pose towards the rest pose the zero offset is (near) the
  // optimum and CMA-ES starts at it with sigma 0.1: more generations must
  // bring its best rollout down towards the zero offset's cost. One run is
  // one draw (300 generations close 1.2-3.6x of the gap, by seed, since the
  // joints carry armature; 1.8-10x before), so every seed must improve and
  // the mean over 4 seeds is held to closing at least a third of the gap
  // (measured: half, 1.96x).
  Fixture f;
  std::vector<double> mean(51), sd(51), rec(mc_sampler_record_size(f.s)), rec_long(rec.size());
  std::vector<double> zero_cost(1), zero_sd(51, 0.0);
  ASSERT_EQ(mc_sampler_set_starts(f.s, 1, f.state.data(), f.mean.data(), zero_sd.data()), 0);
  mc_sampler_run(f.s, 1, 1, 0, 1, 0, zero_cost.data(), nullptr);
  double gap = 0, gap_long = 0;
  for (int seed = 1; seed <= 4; seed++) {
    ASSERT_EQ(mc_sampler_optimize(f.s, 0, seed, 1, 300, 6, 0.1, mean.data(), sd.data(), rec_long.data()), 300 * 6 + 1);
    const int evals = mc_sampler_optimize(f.s, 0, seed, 1, 30, 6, 0.1, mean.data(), sd.data(), rec.data());
    ASSERT_EQ(evals, 30 * 6 + 1) << mc_last_error();
    EXPECT_LT(rec_long[2], rec[2]) << "seed " << seed;
    gap += rec[2] - zero_cost[0];
    gap_long += rec_long[2] - zero_cost[0];
  }
  EXPECT_LT(gap_long, gap * 2.0 / 3.0);
  for (int i = 0; i < 51; i++) {
    EXPECT_TRUE(std::isfinite(mean[i]) && std::isfinite(sd[i]));
    EXPECT_GE(sd[i], 0);
  }
  // the best offset stays inside Table 3 (knee z is pinned to 0)
  EXPECT_EQ(rec[6 + 3 * 3 + 2], 0.0);
  EXPECT_EQ(mc_sampler_optimize(f.s, 5, 3, 1, 30, 6, 0.1, mean.data(), sd.data(), rec.data()), -1);
  EXPECT_NE(std::string(mc_last_error()).find("start 5"), std::string::npos);
}

}  // namespace
