// Native tests of the simulation ABI: load, step, state round trip, errors.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mocon.h"

namespace {

std::string humanoid_xml() {
  std::ifstream in(std::string(MOCON_MUJOCO_MODELS) + "/humanoid/humanoid.xml");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const char* kBall = R"(<mujoco><worldbody><geom type="plane" size="1 1 .1"/>
  <body pos="0 0 1"><freejoint/><geom type="sphere" size=".1"/></body>
  </worldbody></mujoco>)";

std::vector<double> state_of(mc_sim* sim) {
  int dims[MC_DIMS_COUNT];
  mc_sim_dims(sim, dims);
  std::vector<double> s(dims[MC_DIM_STATE]);
  mc_sim_get_state(sim, s.data());
  return s;
}

TEST(Sim, VersionIsMujoco222) {
  EXPECT_STREQ(mc_mujoco_version(), "2.2.2");
  EXPECT_NE(std::string(mc_version()).find("MuJoCo 2.2.2"), std::string::npos);
}

TEST(Sim, LoadsHumanoidAndSteps) {
  mc_sim* sim = mc_sim_from_xml(humanoid_xml().c_str());
  ASSERT_NE(sim, nullptr) << mc_last_error();
  int dims[MC_DIMS_COUNT];
  mc_sim_dims(sim, dims);
  EXPECT_EQ(dims[MC_DIM_NQ], 28);
  EXPECT_EQ(dims[MC_DIM_NV], 27);
  EXPECT_EQ(dims[MC_DIM_STATE], 1 + 28 + 2 * 27 + dims[MC_DIM_NA]);
  EXPECT_EQ(mc_sim_step(sim, 200), 0);
  const std::vector<double> s = state_of(sim);
  EXPECT_NEAR(s[0], 200 * 0.005, 1e-12);  // humanoid.xml: timestep 0.005
  for (double v : s) EXPECT_TRUE(std::isfinite(v));
  mc_sim_free(sim);
}

TEST(Sim, StateRoundTripContinuesBitIdentically) {
  mc_sim* a = mc_sim_from_xml(humanoid_xml().c_str());
  mc_sim* b = mc_sim_from_xml(humanoid_xml().c_str());
  ASSERT_TRUE(a && b);
  mc_sim_step(a, 50);
  const std::vector<double> mid = state_of(a);
  ASSERT_EQ(mc_sim_set_state(b, mid.data()), 0);
  EXPECT_EQ(state_of(b), mid);
  mc_sim_step(a, 50);
  mc_sim_step(b, 50);
  EXPECT_EQ(state_of(a), state_of(b));  // exact: warm start is in the state
  mc_sim_free(a);
  mc_sim_free(b);
}

TEST(Sim, BodyPosesFollowState) {
  mc_sim* sim = mc_sim_from_xml(kBall);
  ASSERT_NE(sim, nullptr) << mc_last_error();
  std::vector<double> poses(2 * 7);
  mc_sim_body_poses(sim, poses.data());
  EXPECT_DOUBLE_EQ(poses[7 + 2], 1.0);  // body 1 at z = 1
  EXPECT_DOUBLE_EQ(poses[7 + 3], 1.0);  // identity quaternion
  mc_sim_step(sim, 100);
  mc_sim_body_poses(sim, poses.data());
  EXPECT_LT(poses[7 + 2], 1.0);  // it fell
  EXPECT_STREQ(mc_sim_body_name(sim, 0), "world");
  mc_sim_free(sim);
}

TEST(Sim, BrokenXmlGivesMessageAndModuleStillWorks) {
  EXPECT_EQ(mc_sim_from_xml("<mujoco><worldbody><body></mujoco>"), nullptr);
  EXPECT_NE(std::string(mc_last_error()).find("MJCF"), std::string::npos) << mc_last_error();
  EXPECT_EQ(mc_sim_from_xml("<mujoco><bogus/></mujoco>"), nullptr);
  EXPECT_NE(std::string(mc_last_error()).find("bogus"), std::string::npos) << mc_last_error();
  EXPECT_EQ(mc_sim_from_xml(""), nullptr);
  mc_sim* sim = mc_sim_from_xml(kBall);
  ASSERT_NE(sim, nullptr);
  EXPECT_STREQ(mc_last_error(), "");
  mc_sim_free(sim);
}

TEST(Sim, NonFiniteStateIsRejectedAndChangesNothing) {
  mc_sim* sim = mc_sim_from_xml(kBall);
  ASSERT_NE(sim, nullptr);
  const std::vector<double> before = state_of(sim);
  std::vector<double> bad = before;
  bad[3] = NAN;
  EXPECT_EQ(mc_sim_set_state(sim, bad.data()), -1);
  EXPECT_NE(std::string(mc_last_error()).find("not finite"), std::string::npos);
  EXPECT_EQ(state_of(sim), before);
  mc_sim_free(sim);
}

}  // namespace
