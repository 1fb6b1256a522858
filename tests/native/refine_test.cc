// Native tests of the kinematic refinement (mc_refine_*): a standing motion
// sunk 3 cm into the floor comes out of it while its joints move little, on
// the flat ground and on a scene SDF; without the interaction stage it stays
// in; the kinetic term smooths; the pose prior pulls; bad input is an error.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "mocon.h"
#include "../../wasm/src/sim.h"

namespace {

// Table 4 without the shape prior, with sweep limits.
const std::vector<double> kTable4 = {
    1.0, 4040.0, 1000.0, 0.0, 10,  //
    1.0, 404.0, 500.0, 0.0, 10,    //
    1.0, 57.4, 250.0, 0.0, 10,     //
    1.0, 1.78, 200.0, 4500.0, 20,
};

struct Fixture {
  mc_character* ch = nullptr;
  mc_sim* sim = nullptr;
  mc_refine* r = nullptr;
  int nq = 0;
  Fixture() {
    ch = mc_character_build(nullptr, 0, nullptr);
    sim = mc_sim_from_character(ch);
    r = mc_refine_create(ch);
    nq = sim->m->nq;
  }
  ~Fixture() {
    mc_refine_free(r);
    mc_sim_free(sim);
    mc_character_free(ch);
  }
  // 60 frames at 30 Hz: the rest pose (standing on z = 0) walking its root
  // slowly along x and swinging both arms, lowered by `sink` metres.
  std::vector<double> motion(double sink) const {
    const int frames = 60;
    std::vector<double> q(frames * nq);
    for (int t = 0; t < frames; t++) {
      double* f = q.data() + t * nq;
      mju_copy(f, sim->m->qpos0, nq);
      f[0] += 0.004 * t;
      f[2] -= sink;
      for (int i = 0; i < MC_MOVABLE_JOINTS; i++) {
        const mocon::PdJoint& j = sim->pd[i];
        if (j.smpl != 16 && j.smpl != 17) continue;  // shoulders
        const double axis[3] = {0, 0, 1};
        mju_axisAngle2Quat(f + j.qposadr, axis, 0.6 * std::sin(t / 6.0));
      }
    }
    return q;
  }
  // World positions of every body and site (the 24 SMPL joints) for one qpos.
  std::vector<double> joints(const double* qpos) const {
    mju_copy(sim->d->qpos, qpos, nq);
    mj_kinematics(sim->m, sim->d);
    std::vector<double> x(sim->d->xpos + 3, sim->d->xpos + 3 * sim->m->nbody);
    x.insert(x.end(), sim->d->site_xpos, sim->d->site_xpos + 3 * sim->m->nsite);
    return x;
  }
  double lowest(const double* qpos) const {
    mju_copy(sim->d->qpos, qpos, nq);
    return mc_sim_lowest_point(sim);
  }
  double mean_shift(const std::vector<double>& a, const std::vector<double>& b, int frames) const {
    double sum = 0;
    int n = 0;
    for (int t = 0; t < frames; t++) {
      const std::vector<double> xa = joints(a.data() + t * nq), xb = joints(b.data() + t * nq);
      for (size_t k = 0; k < xa.size(); k += 3, n++) {
        sum += std::sqrt(std::pow(xa[k] - xb[k], 2) + std::pow(xa[k + 1] - xb[k + 1], 2) + std::pow(xa[k + 2] - xb[k + 2], 2));
      }
    }
    return sum / n;
  }
  int run(const std::vector<double>& in, const std::vector<double>& stages, const mc_sdf* sdf, std::vector<double>* out,
          std::vector<double>* report = nullptr) {
    const int frames = (int)in.size() / nq, n = (int)stages.size() / MC_REFINE_STAGE_COUNT;
    out->assign(in.size(), 0);
    std::vector<double> rep(n * MC_REFINE_REPORT_COUNT);
    const int rc = mc_refine_run(r, in.data(), frames, 30, stages.data(), n, sdf, out->data(), rep.data());
    if (report) *report = rep;
    return rc;
  }
  void set_identity_prior(double sigma) {
    std::vector<double> mean(MC_TARGET_DOF, 0), w(MC_TARGET_DOF * MC_TARGET_DOF, 0);
    for (int i = 0; i < MC_TARGET_DOF; i++) w[i * MC_TARGET_DOF + i] = 1 / sigma;
    ASSERT_EQ(mc_refine_set_pose_prior(r, mean.data(), w.data()), 0) << mc_last_error();
  }
};

TEST(Refine, LiftsAMotionSunkIntoTheFloorOutOfIt) {
  Fixture fx;
  fx.set_identity_prior(1.0);
  const std::vector<double> in = fx.motion(0.03);
  const int frames = (int)in.size() / fx.nq;
  for (int t = 0; t < frames; t++) ASSERT_NEAR(fx.lowest(in.data() + t * fx.nq), -0.03, 1e-3);
  std::vector<double> out, report;
  ASSERT_EQ(fx.run(in, kTable4, nullptr, &out, &report), 0) << mc_last_error();
  double worst = INFINITY;
  for (int t = 0; t < frames; t++) worst = std::fmin(worst, fx.lowest(out.data() + t * fx.nq));
  EXPECT_GE(worst, -0.005);
  // planted feet are pulled onto the floor, not lifted above it
  EXPECT_LE(worst, 0.005);
  const double shift = fx.mean_shift(in, out, frames);
  std::printf("sunk 3 cm: lowest point after %.2f mm, mean joint shift %.1f mm, sweeps %g %g %g %g\n", worst * 1000,
              shift * 1000, report[MC_REFINE_R_SWEEPS], report[MC_REFINE_REPORT_COUNT + MC_REFINE_R_SWEEPS],
              report[2 * MC_REFINE_REPORT_COUNT + MC_REFINE_R_SWEEPS], report[3 * MC_REFINE_REPORT_COUNT + MC_REFINE_R_SWEEPS]);
  EXPECT_LT(shift, 0.03);
  EXPECT_GT(shift, 0.002);
  // the stages ran; the last one removed the interaction cost it started with
  EXPECT_GT(report[3 * MC_REFINE_REPORT_COUNT + MC_REFINE_R_SWEEPS], 0);
  EXPECT_LT(report[3 * MC_REFINE_REPORT_COUNT + MC_REFINE_R_INTERACTION], report[2 * MC_REFINE_REPORT_COUNT + MC_REFINE_R_INTERACTION] * 0.01);
}

TEST(Refine, PlantedFeetFloatingAreBroughtDownFeetFarUpAreNot) {
  Fixture fx;
  fx.set_identity_prior(1.0);
  for (const double lift : {0.06, 0.3}) {
    const std::vector<double> in = fx.motion(-lift);
    std::vector<double> out;
    ASSERT_EQ(fx.run(in, kTable4, nullptr, &out), 0) << mc_last_error();
    double lowest = INFINITY, highest = -INFINITY;
    for (int t = 0; t < (int)in.size() / fx.nq; t++) {
      lowest = std::fmin(lowest, fx.lowest(out.data() + t * fx.nq));
      highest = std::fmax(highest, fx.lowest(out.data() + t * fx.nq));
    }
    if (lift < 0.1) {  // standing still 6 cm up: the contact term puts the feet on the floor
      EXPECT_GE(lowest, -0.005);
      EXPECT_LE(highest, 0.005);
    } else {  // 30 cm up is no contact (a jump): left in the air
      EXPECT_NEAR(lowest, lift, 0.005);
    }
  }
}

TEST(Refine, WithoutTheInteractionStageThePenetrationStays) {
  Fixture fx;
  fx.set_identity_prior(1.0);
  const std::vector<double> in = fx.motion(0.03);
  std::vector<double> stages(kTable4.begin(), kTable4.begin() + 3 * MC_REFINE_STAGE_COUNT), out;
  ASSERT_EQ(fx.run(in, stages, nullptr, &out), 0) << mc_last_error();
  EXPECT_LT(fx.lowest(out.data() + 10 * fx.nq), -0.025);
}

TEST(Refine, SceneSdfOfTheFloorGivesTheSameResultAsTheFlatGround) {
  Fixture fx;
  fx.set_identity_prior(1.0);
  const double desc[3] = {0, 0, 0};
  mc_scene* scene = mc_scene_create(desc, 3);
  ASSERT_NE(scene, nullptr) << mc_last_error();
  const double centre[2] = {0, 0};
  int size[2];
  mc_scene_mesh_size(scene, centre, 2, size);
  std::vector<double> v(3 * size[0]);
  std::vector<int> tri(3 * size[1]);
  mc_scene_mesh(scene, centre, 2, v.data(), tri.data());
  mc_sdf* sdf = mc_sdf_build(v.data(), size[0], tri.data(), size[1], 256, 0.5);
  ASSERT_NE(sdf, nullptr) << mc_last_error();
  const std::vector<double> in = fx.motion(0.03);
  std::vector<double> flat, field;
  ASSERT_EQ(fx.run(in, kTable4, nullptr, &flat), 0) << mc_last_error();
  ASSERT_EQ(fx.run(in, kTable4, sdf, &field), 0) << mc_last_error();
  const int frames = (int)in.size() / fx.nq;
  for (int t = 0; t < frames; t++) {
    EXPECT_NEAR(fx.lowest(field.data() + t * fx.nq), fx.lowest(flat.data() + t * fx.nq), 0.002) << "frame " << t;
    mju_copy(fx.sim->d->qpos, field.data() + t * fx.nq, fx.nq);
    EXPECT_GE(mc_sim_scene_clearance(fx.sim, sdf), -0.005) << "frame " << t;
  }
  mc_sdf_free(sdf);
  mc_scene_free(scene);
}

TEST(Refine, KineticTermSmoothsJitter) {
  Fixture fx;
  std::vector<double> in = fx.motion(0);
  const int frames = (int)in.size() / fx.nq;
  for (int t = 0; t < frames; t++) in[t * fx.nq] += (t % 2 ? 0.01 : -0.01);  // 1 cm zig-zag of the root
  auto jitter = [&](const std::vector<double>& q) {
    double s = 0;
    for (int t = 1; t + 1 < frames; t++) s += std::fabs(q[(t - 1) * fx.nq] - 2 * q[t * fx.nq] + q[(t + 1) * fx.nq]);
    return s / (frames - 2);
  };
  std::vector<double> smooth, data_only;
  ASSERT_EQ(fx.run(in, {1, 0, 200, 0, 20}, nullptr, &smooth), 0) << mc_last_error();
  ASSERT_EQ(fx.run(in, {1, 0, 0, 0, 20}, nullptr, &data_only), 0) << mc_last_error();
  EXPECT_NEAR(jitter(data_only), jitter(in), 1e-3 * jitter(in));
  EXPECT_LT(jitter(smooth), 0.5 * jitter(in));
}

TEST(Refine, PosePriorPullsTowardsItsMean) {
  Fixture fx;
  fx.set_identity_prior(0.1);
  const std::vector<double> in = fx.motion(0);
  std::vector<double> weak, strong;
  ASSERT_EQ(fx.run(in, {1, 0.001, 0, 0, 10}, nullptr, &weak), 0) << mc_last_error();
  ASSERT_EQ(fx.run(in, {1, 1e5, 0, 0, 10}, nullptr, &strong), 0) << mc_last_error();
  // frame 9: the shoulders are 0.6 sin(1.5) ~ 0.6 rad from the prior's mean (rest)
  auto shoulder_angle = [&](const std::vector<double>& q) {
    for (int i = 0; i < MC_MOVABLE_JOINTS; i++) {
      if (fx.sim->pd[i].smpl == 16) return 2 * std::acos(std::fmin(1.0, std::fabs(q[9 * fx.nq + fx.sim->pd[i].qposadr])));
    }
    return -1.0;
  };
  EXPECT_NEAR(shoulder_angle(weak), shoulder_angle(in), 0.01);
  EXPECT_LT(shoulder_angle(strong), 0.5 * shoulder_angle(in));
}

TEST(Refine, BadInputIsAClearError) {
  Fixture fx;
  std::vector<double> in = fx.motion(0), out;
  std::vector<double> nan = in;
  nan[2 * fx.nq + 5] = NAN;
  EXPECT_EQ(fx.run(nan, {1, 0, 0, 0, 1}, nullptr, &out), -1);
  EXPECT_STREQ(mc_last_error(), "refine: qpos of frame 2 value 5 is not finite");
  EXPECT_EQ(fx.run(in, {1, 1, 0, 0, 1}, nullptr, &out), -1);
  EXPECT_STREQ(mc_last_error(), "refine: stage 1 has a pose prior weight but no pose prior is set");
  EXPECT_EQ(fx.run(in, {1, 0, -1, 0, 1}, nullptr, &out), -1);
  EXPECT_STREQ(mc_last_error(), "refine: stage 1 has a weight that is negative or not finite");
  EXPECT_EQ(fx.run(in, {1, 0, 0, 0, 1.5}, nullptr, &out), -1);
  EXPECT_STREQ(mc_last_error(), "refine: stage 1 sweeps must be a whole number 0..1000");
  std::vector<double> zero = in;
  for (int k = 3; k < 7; k++) zero[k] = 0;
  EXPECT_EQ(fx.run(zero, {1, 0, 0, 0, 1}, nullptr, &out), -1);
  EXPECT_STREQ(mc_last_error(), "refine: frame 0 has a zero quaternion at qpos 3");
  std::vector<double> rep(MC_REFINE_REPORT_COUNT);
  EXPECT_EQ(mc_refine_run(fx.r, in.data(), 0, 30, kTable4.data(), 1, nullptr, out.data(), rep.data()), -1);
  EXPECT_STREQ(mc_last_error(), "refine: frames must be 1..1000000, got 0");
  EXPECT_EQ(mc_refine_run(fx.r, in.data(), 1, 30, kTable4.data(), 0, nullptr, out.data(), rep.data()), -1);
  EXPECT_STREQ(mc_last_error(), "refine: 1..16 stages expected, got 0");
  std::vector<double> mean(MC_TARGET_DOF, 0), w(MC_TARGET_DOF * MC_TARGET_DOF, 0);
  w[7] = INFINITY;
  EXPECT_EQ(mc_refine_set_pose_prior(fx.r, mean.data(), w.data()), -1);
  EXPECT_STREQ(mc_last_error(), "pose prior: whitening value 7 is not finite");
  // still usable afterwards
  EXPECT_EQ(fx.run(in, {1, 0, 0, 0, 1}, nullptr, &out), 0) << mc_last_error();
}

}  // namespace
