// Native tests of the physical character: structure, mass, rest pose,
// symmetry, standing under PD, bad skeletons.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "mocon.h"
#include "../../wasm/src/character.h"
#include "../../wasm/src/pd.h"
#include "../../wasm/src/sim.h"

namespace {

std::vector<double> neutral_joints() {
  mc_character* ch = mc_character_build(nullptr, 0, nullptr);
  std::vector<double> j(72);
  mc_character_rest_joints(ch, j.data());
  mc_character_free(ch);
  return j;
}

struct Standing {
  double max_pelvis_drift = 0;   // |z - z0| of the pelvis, m
  double min_foot_z = 1e9;       // lowest foot-box point, m
  bool unstable = false;
};

// Lowest point of the two foot boxes in world z (box corners).
double lowest_foot_z(const mjModel* m, const mjData* d) {
  double lo = 1e9;
  for (int g = 0; g < m->ngeom; g++) {
    if (m->geom_type[g] != mjGEOM_BOX) continue;
    const char* body = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]);
    if (std::string(body).find("ankle") == std::string::npos) continue;
    const double* s = m->geom_size + 3 * g;
    const double* R = d->geom_xmat + 9 * g;
    for (int c = 0; c < 8; c++) {
      const double l[3] = {(c & 1 ? 1 : -1) * s[0], (c & 2 ? 1 : -1) * s[1], (c & 4 ? 1 : -1) * s[2]};
      const double z = d->geom_xpos[3 * g + 2] + R[6] * l[0] + R[7] * l[1] + R[8] * l[2];
      lo = std::fmin(lo, z);
    }
  }
  return lo;
}

Standing stand(const double* options, double seconds) {
  mc_character* ch = mc_character_build(nullptr, 0, options);
  EXPECT_NE(ch, nullptr) << mc_last_error();
  mc_sim* sim = mc_sim_from_character(ch);
  Standing r;
  const double z0 = sim->d->qpos[2];
  const int steps = (int)std::lround(seconds * 240);
  for (int i = 0; i < steps; i++) {
    if (mc_sim_control_step(sim, 1) != 0) {
      r.unstable = true;
      break;
    }
    mj_kinematics(sim->m, sim->d);
    for (int k = 0; k < sim->m->nq; k++) {
      if (!std::isfinite(sim->d->qpos[k])) r.unstable = true;
    }
    r.max_pelvis_drift = std::fmax(r.max_pelvis_drift, std::fabs(sim->d->qpos[2] - z0));
    if (i > 24) r.min_foot_z = std::fmin(r.min_foot_z, lowest_foot_z(sim->m, sim->d));  // after touch-down
  }
  mc_sim_free(sim);
  mc_character_free(ch);
  return r;
}

TEST(Character, StructureOfThePaper) {
  mc_character* ch = mc_character_build(nullptr, 0, nullptr);
  ASSERT_NE(ch, nullptr) << mc_last_error();
  mc_sim* sim = mc_sim_from_character(ch);
  const mjModel* m = sim->m;
  EXPECT_EQ(m->nv, 57);
  EXPECT_EQ(m->nq, 7 + 17 * 4);
  int balls = 0, frees = 0;
  for (int j = 0; j < m->njnt; j++) {
    balls += m->jnt_type[j] == mjJNT_BALL;
    frees += m->jnt_type[j] == mjJNT_FREE;
  }
  EXPECT_EQ(balls, 17);
  EXPECT_EQ(frees, 1);
  // 20 links (pelvis + 17 jointed + 2 fixed wrists) + world
  EXPECT_EQ(m->nbody, 21);
  for (const char* wrist : {"left_wrist", "right_wrist"}) {
    const int b = mj_name2id(m, mjOBJ_BODY, wrist);
    ASSERT_GE(b, 0);
    EXPECT_EQ(m->body_jntnum[b], 0) << wrist << " must be fixed";
  }
  double mass = 0;
  for (int b = 1; b < m->nbody; b++) mass += m->body_mass[b];
  EXPECT_NEAR(mass, 53.5, 1e-9);
  EXPECT_NEAR(m->opt.timestep * sim->substeps, 1.0 / 240, 1e-15);  // control at 240 Hz
  EXPECT_EQ(sim->substeps, 1);                                       // Table 2's 2 halved (docs/character.md)
  EXPECT_EQ(m->opt.iterations, 10);                                  // Table 2: NumSolverIterations
  EXPECT_EQ(m->opt.solver, mjSOL_PGS);                               // PyBullet's solver is PGS
  for (int j = 0; j < m->njnt; j++) {
    if (m->jnt_type[j] != mjJNT_BALL) continue;
    for (int k = 0; k < 3; k++) EXPECT_EQ(m->dof_armature[m->jnt_dofadr[j] + k], 0.05);  // docs/character.md
  }
  EXPECT_NEAR(m->opt.gravity[2], -9.81, 1e-15);
  mc_sim_free(sim);
  mc_character_free(ch);
}

TEST(Character, RestPoseJointsEqualSymmetrisedInput) {
  mc_character* ch = mc_character_build(nullptr, 0, nullptr);
  std::vector<double> j(72);
  mc_character_rest_joints(ch, j.data());
  mc_sim* sim = mc_sim_from_character(ch);
  const mjModel* m = sim->m;
  mj_kinematics(m, sim->d);
  // world = Rx(+90) * (J - J_pelvis) + pelvis world position
  const double* p0 = sim->d->xpos + 3 * mj_name2id(m, mjOBJ_BODY, "pelvis");
  for (int k = 0; k < 24; k++) {
    const char* name = mocon::kSmplNames[k];
    int b = mj_name2id(m, mjOBJ_BODY, name);
    const double* x = b >= 0 ? sim->d->xpos + 3 * b : sim->d->site_xpos + 3 * mj_name2id(m, mjOBJ_SITE, name);
    const double rel[3] = {j[3 * k] - j[0], j[3 * k + 1] - j[1], j[3 * k + 2] - j[2]};
    const double want[3] = {p0[0] + rel[0], p0[1] - rel[2], p0[2] + rel[1]};
    for (int a = 0; a < 3; a++) EXPECT_NEAR(x[a], want[a], 1e-3) << name << " axis " << a;
  }
  // left and right bone lengths equal
  for (int k = 1; k < 24; k++) {
    const int mk = mocon::smpl_mirror(k);
    auto len = [&](int c) {
      const int p = mocon::kSmplParents[c];
      return std::hypot(j[3 * c] - j[3 * p], j[3 * c + 1] - j[3 * p + 1], j[3 * c + 2] - j[3 * p + 2]);
    };
    EXPECT_NEAR(len(k), len(mk), 1e-12) << mocon::kSmplNames[k];
  }
  mc_sim_free(sim);
  mc_character_free(ch);
}

// Table 1's gains keep the simulation numerically stable with implicit
// damping, but are too soft to hold any upright pose without feedback (see
// docs/character.md: sum of m g h / Kp along the chain > 1); twice the gains
// hold it. Balance is the sampler's job; this pins both facts.
TEST(Character, StandsUnderPdForTenSecondsWithDoubledGains) {
  double o[MC_OPT_COUNT];
  mc_character_default_options(o);
  o[MC_OPT_GAIN_SCALE] = 2;
  const Standing r = stand(o, 10.0);
  EXPECT_FALSE(r.unstable);
  EXPECT_LE(r.max_pelvis_drift, 0.03);
  EXPECT_GE(r.min_foot_z, -0.005);
  std::printf("standing 10 s, gains x2: pelvis drift %.4f m, lowest foot point %.4f m\n", r.max_pelvis_drift,
              r.min_foot_z);
}

// Explicit Kd on Table 1's 0.001 kg m^2 links at 1/480 s (Kd h / I = 40-100)
// blew up within a few steps; the joints' armature (0.05 kg m^2, Kd h / I
// about 1.2 at the ankle) keeps explicit PD stable too, but only the implicit
// damping is stable by construction, so it stays the default.
TEST(Character, TableOneGainsAreNumericallyStableUnderImplicitAndExplicitDamping) {
  const Standing implicit = stand(nullptr, 10.0);
  EXPECT_FALSE(implicit.unstable);  // it may fall over, but never blows up
  double o[MC_OPT_COUNT];
  mc_character_default_options(o);
  o[MC_OPT_IMPLICIT_DAMPING] = 0;
  EXPECT_FALSE(stand(o, 10.0).unstable);
}

TEST(Character, BadSkeletonsAreRejectedWithAReason) {
  std::vector<double> j = neutral_joints();
  auto expect_error = [](const std::vector<double>& v, int n, const char* needle) {
    EXPECT_EQ(mc_character_build(v.data(), n, nullptr), nullptr);
    EXPECT_NE(std::string(mc_last_error()).find(needle), std::string::npos) << mc_last_error();
  };
  std::vector<double> nan = j;
  nan[3 * 7 + 1] = NAN;
  expect_error(nan, 72, "left_ankle");
  std::vector<double> zero = j;
  for (int a = 0; a < 3; a++) zero[3 * 4 + a] = zero[3 * 1 + a];  // knee on the hip
  expect_error(zero, 72, "left_hip -> left_knee");
  expect_error(j, 69, "expected 72 values");
  std::vector<double> huge = j;
  huge[5] = 1e6;
  expect_error(huge, 72, "metres");
  double bad_opts[MC_OPT_COUNT];
  mc_character_default_options(bad_opts);
  bad_opts[MC_OPT_TOTAL_MASS] = 10;  // less than the links weigh
  EXPECT_EQ(mc_character_build(nullptr, 0, bad_opts), nullptr);
  EXPECT_NE(std::string(mc_last_error()).find("total_mass"), std::string::npos);
  // and the module still builds afterwards
  mc_character* ok = mc_character_build(j.data(), 72, nullptr);
  EXPECT_NE(ok, nullptr);
  mc_character_free(ok);
}

TEST(Character, PdTorquesAreClampedToTheForceLimit) {
  mc_character* ch = mc_character_build(nullptr, 0, nullptr);
  mc_sim* sim = mc_sim_from_character(ch);
  std::vector<double> targets(51, 0.0);
  targets[0] = 1.5;  // left hip: 1.5 rad error x Kp 500 = 750 Nm > 300 limit
  ASSERT_EQ(mc_sim_set_pd_targets(sim, targets.data()), 0);
  ASSERT_EQ(mc_sim_control_step(sim, 1), 0);
  std::vector<double> tau(51);
  mc_sim_pd_torques(sim, tau.data());
  EXPECT_DOUBLE_EQ(tau[0], 300.0);
  for (int i = 0; i < 51; i++) EXPECT_LE(std::fabs(tau[i]), 300.0);
  targets[4] = NAN;
  EXPECT_EQ(mc_sim_set_pd_targets(sim, targets.data()), -1);
  EXPECT_NE(std::string(mc_last_error()).find("right_hip"), std::string::npos) << mc_last_error();
  mc_sim_free(sim);
  mc_character_free(ch);
}

TEST(Character, PdDampsTheVelocityErrorAgainstATargetVelocity) {
  mc_character* ch = mc_character_build(nullptr, 0, nullptr);
  mc_sim* sim = mc_sim_from_character(ch);
  const mocon::PdJoint& knee = sim->pd[3];  // left knee: Kp 400, Kd 40
  ASSERT_EQ(std::string(mj_id2name(sim->m, mjOBJ_JOINT, sim->m->dof_jntid[knee.dofadr])).find("left_knee"), 0u);
  // at the target pose (rest), moving at 2 rad/s about x
  std::vector<double> targets(4 * 17, 0.0), torques(51), target_vel(sim->m->nv, 0.0);
  for (int j = 0; j < 17; j++) mju_copy4(targets.data() + 4 * j, sim->d->qpos + sim->pd[j].qposadr);
  sim->d->qvel[knee.dofadr] = 2.0;
  mocon::pd_apply(sim->m, sim->d, sim->pd.data(), targets.data(), true, torques.data());
  EXPECT_DOUBLE_EQ(torques[9], -40.0 * 2.0);  // against 0: brakes the motion
  target_vel[knee.dofadr] = 1.5;
  mocon::pd_apply(sim->m, sim->d, sim->pd.data(), targets.data(), true, torques.data(), target_vel.data());
  EXPECT_DOUBLE_EQ(torques[9], -40.0 * (2.0 - 1.5));
  // with implicit damping MuJoCo subtracts Kd * omega itself: it is added back
  EXPECT_DOUBLE_EQ(sim->d->qfrc_applied[knee.dofadr], -40.0 * (2.0 - 1.5) + 40.0 * 2.0);
  mc_sim_free(sim);
  mc_character_free(ch);
}

// Kd in the mass: the joints' armature gains h * Kd and MuJoCo damps nothing,
// so mj_Euler skips its second factorisation. Away from contacts that is the
// same implicit step as MuJoCo's joint damping with Kd * omega added back
// ((M + h Kd) qacc = tau - bias either way); only the contact solve, which
// now sees h * Kd too, differs.
TEST(Character, KdInTheMassIsMujocosImplicitDampingAwayFromContacts) {
  double o[MC_OPT_COUNT];
  mc_character_default_options(o);
  EXPECT_EQ(o[MC_OPT_DAMPING_IN_MASS], 0);
  o[MC_OPT_GAIN_SCALE] = 2;
  mc_character* joint = mc_character_build(nullptr, 0, o);
  o[MC_OPT_DAMPING_IN_MASS] = 1;
  mc_character* mass = mc_character_build(nullptr, 0, o);
  ASSERT_NE(joint, nullptr);
  ASSERT_NE(mass, nullptr);
  mc_sim* a = mc_sim_from_character(joint);
  mc_sim* b = mc_sim_from_character(mass);
  const mocon::PdJoint& hip = a->pd[0];
  const double h = a->m->opt.timestep;
  EXPECT_DOUBLE_EQ(a->m->dof_damping[hip.dofadr], hip.kd);
  EXPECT_EQ(b->m->dof_damping[hip.dofadr], 0.0);
  EXPECT_NEAR(b->m->dof_armature[hip.dofadr] - a->m->dof_armature[hip.dofadr], h * hip.kd, 1e-12);
  // 1 m up, so nothing touches during the swing; both legs and an arm driven
  std::vector<double> targets(51, 0.0);
  targets[0] = 0.8, targets[3] = -0.6, targets[9] = 1.2, targets[3 * 12 + 2] = 1.0;
  for (mc_sim* s : {a, b}) {
    s->d->qpos[2] += 1.0;
    ASSERT_EQ(mc_sim_set_pd_targets(s, targets.data()), 0);
    ASSERT_EQ(mc_sim_control_step(s, 48), 0);
    EXPECT_EQ(s->d->ncon, 0);
  }
  double moved = 0, apart = 0;
  for (int i = 7; i < a->m->nq; i++) {
    apart = std::fmax(apart, std::fabs(a->d->qpos[i] - b->d->qpos[i]));
    moved = std::fmax(moved, std::fabs(a->d->qpos[i] - b->m->qpos0[i]));
  }
  EXPECT_GT(moved, 0.1);
  EXPECT_LT(apart, 1e-9);
  mc_sim_free(a);
  mc_sim_free(b);
  mc_character_free(joint);
  mc_character_free(mass);
  // and standing on the floor with it holds as MuJoCo's damping does
  double s[MC_OPT_COUNT];
  mc_character_default_options(s);
  s[MC_OPT_GAIN_SCALE] = 2;
  s[MC_OPT_DAMPING_IN_MASS] = 1;
  const Standing r = stand(s, 10.0);
  EXPECT_FALSE(r.unstable);
  EXPECT_LE(r.max_pelvis_drift, 0.03);
  EXPECT_GE(r.min_foot_z, -0.005);
}

}  // namespace
