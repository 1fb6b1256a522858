// Native tests of the balance test (mc_sim_balance): the centre of pressure
// a motion needs, against hand-computed answers for a box on the floor, and
// the support polygon's distance function.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mocon.h"
#include "../../wasm/src/balance.h"

namespace {

// A 2 kg box, 0.2 x 0.2 x 0.1 m, its centre of mass 0.05 m above the floor.
std::string box_xml(double z) {
  return R"(<mujoco><option gravity="0 0 -9.81"/><worldbody><geom type="plane" size="1 1 .1"/>
  <body pos="0.3 -0.2 )" + std::to_string(z) + R"("><freejoint/><geom type="box" size=".1 .1 .05" mass="2"/></body>
  </worldbody></mujoco>)";
}

std::vector<double> balance(mc_sim* sim, const std::vector<double>& qacc, double height = 0.01) {
  std::vector<double> out(MC_BALANCE_COUNT, -7);
  EXPECT_EQ(mc_sim_balance(sim, qacc.data(), nullptr, 0, height, out.data()), 0) << mc_last_error();
  return out;
}

TEST(Balance, BoxAtRestPressesUnderItsCentre) {
  mc_sim* sim = mc_sim_from_xml(box_xml(0.05).c_str());
  ASSERT_NE(sim, nullptr) << mc_last_error();
  const std::vector<double> b = balance(sim, std::vector<double>(6, 0.0));
  EXPECT_NEAR(b[MC_BALANCE_WEIGHT_SHARE], 1.0, 1e-9);
  EXPECT_NEAR(b[MC_BALANCE_COP_X], 0.3, 1e-9);
  EXPECT_NEAR(b[MC_BALANCE_COP_Y], -0.2, 1e-9);
  EXPECT_EQ(b[MC_BALANCE_OUTSIDE], 0.0);
  mc_sim_free(sim);
}

TEST(Balance, TorqueOfATurnedRootIsTakenInItsOwnFrame) {
  // the root turned 90 degrees about z, its mass 5 cm along its own x, which
  // is world +y: the pressure must be under the mass, not 5 cm along world x
  mc_sim* sim = mc_sim_from_xml(R"(<mujoco><worldbody><geom type="plane" size="1 1 .1"/>
    <body pos="0.3 -0.2 0.05" quat="0.70710678118654757 0 0 0.70710678118654757"><freejoint/>
    <geom type="box" size=".1 .1 .05" pos="0.05 0 0" mass="2"/></body></worldbody></mujoco>)");
  ASSERT_NE(sim, nullptr) << mc_last_error();
  const std::vector<double> b = balance(sim, std::vector<double>(6, 0.0));
  EXPECT_NEAR(b[MC_BALANCE_COP_X], 0.3, 1e-9);
  EXPECT_NEAR(b[MC_BALANCE_COP_Y], -0.15, 1e-9);
  // spinning up at 50 rad/s^2 about the root's vertical axis drags the mass
  // (5 cm off the axis) along -x at 2.5 m/s^2: the pressure moves h a / g
  // the other way, 0.05 x 2.5 / 9.81 m
  const std::vector<double> spin = balance(sim, {0, 0, 0, 0, 0, 50});
  EXPECT_NEAR(spin[MC_BALANCE_COP_X], 0.3 + 0.05 * 2.5 / 9.81, 1e-9);
  EXPECT_NEAR(spin[MC_BALANCE_COP_Y], -0.15, 1e-9);
  mc_sim_free(sim);
}

TEST(Balance, AcceleratingSidewaysMovesThePressureBehindTheBox) {
  // a horizontal acceleration a needs the centre of pressure h a / g behind
  // the centre of mass: 0.05 m x 4 = 0.2 m, which is 0.1 m past the box's edge
  mc_sim* sim = mc_sim_from_xml(box_xml(0.05).c_str());
  ASSERT_NE(sim, nullptr);
  const std::vector<double> b = balance(sim, {4 * 9.81, 0, 0, 0, 0, 0});
  EXPECT_NEAR(b[MC_BALANCE_WEIGHT_SHARE], 1.0, 1e-9);
  EXPECT_NEAR(b[MC_BALANCE_COP_X], 0.3 - 0.2, 1e-9);
  EXPECT_NEAR(b[MC_BALANCE_OUTSIDE], 0.1, 1e-9);
  // half that stays on the box
  EXPECT_EQ(balance(sim, {2 * 9.81, 0, 0, 0, 0, 0})[MC_BALANCE_OUTSIDE], 0.0);
  mc_sim_free(sim);
}

TEST(Balance, FallingNeedsNoSupportAndFloatingHasNone) {
  mc_sim* sim = mc_sim_from_xml(box_xml(0.05).c_str());
  const std::vector<double> free_fall = balance(sim, {0, 0, -9.81, 0, 0, 0});
  EXPECT_NEAR(free_fall[MC_BALANCE_WEIGHT_SHARE], 0.0, 1e-9);
  EXPECT_TRUE(std::isnan(free_fall[MC_BALANCE_OUTSIDE]));
  mc_sim_free(sim);
  // held still half a metre up: it needs its weight and nothing is near the floor
  sim = mc_sim_from_xml(box_xml(0.5).c_str());
  EXPECT_TRUE(std::isinf(balance(sim, std::vector<double>(6, 0.0))[MC_BALANCE_OUTSIDE]));
  // a generous height counts the lifted box as support again
  EXPECT_EQ(balance(sim, std::vector<double>(6, 0.0), 0.5)[MC_BALANCE_OUTSIDE], 0.0);
  mc_sim_free(sim);
}

TEST(Balance, SupportIncludesTheWindowsFrames) {
  // held half a metre up, but on the floor in a neighbouring frame of the
  // window: that frame's points carry it, and the sim keeps its own qpos
  mc_sim* sim = mc_sim_from_xml(box_xml(0.5).c_str());
  int dims[MC_DIMS_COUNT];
  mc_sim_dims(sim, dims);
  std::vector<double> before(dims[MC_DIM_STATE]), after(dims[MC_DIM_STATE]);
  mc_sim_get_state(sim, before.data());
  const std::vector<double> qacc(6, 0.0), window = {0.3, -0.2, 0.05, 1, 0, 0, 0};
  std::vector<double> out(MC_BALANCE_COUNT);
  ASSERT_EQ(mc_sim_balance(sim, qacc.data(), window.data(), 1, 0.01, out.data()), 0) << mc_last_error();
  EXPECT_EQ(out[MC_BALANCE_OUTSIDE], 0.0);
  mc_sim_get_state(sim, after.data());
  EXPECT_EQ(before, after);
  // the window moved 0.3 m aside: the pressure under the box is 0.2 m off that support
  const std::vector<double> aside = {0.6, -0.2, 0.05, 1, 0, 0, 0};
  ASSERT_EQ(mc_sim_balance(sim, qacc.data(), aside.data(), 1, 0.01, out.data()), 0);
  EXPECT_NEAR(out[MC_BALANCE_OUTSIDE], 0.2, 1e-9);
  std::vector<double> bad = window;
  bad[2] = NAN;
  EXPECT_EQ(mc_sim_balance(sim, qacc.data(), bad.data(), 1, 0.01, out.data()), -1);
  EXPECT_NE(std::string(mc_last_error()).find("window qpos 0 value 2 is not finite"), std::string::npos) << mc_last_error();
  EXPECT_EQ(mc_sim_balance(sim, qacc.data(), nullptr, -1, 0.01, out.data()), -1);
  mc_sim_free(sim);
}

TEST(Balance, CharacterStandingInItsRestPoseIsBalanced) {
  mc_character* ch = mc_character_build(nullptr, 0, nullptr);
  ASSERT_NE(ch, nullptr) << mc_last_error();
  mc_sim* sim = mc_sim_from_character(ch);
  const std::vector<double> b = balance(sim, std::vector<double>(57, 0.0));
  EXPECT_NEAR(b[MC_BALANCE_WEIGHT_SHARE], 1.0, 1e-9);
  EXPECT_EQ(b[MC_BALANCE_OUTSIDE], 0.0);
  mc_sim_free(sim);
  mc_character_free(ch);
}

TEST(Balance, BadInputIsRefused) {
  mc_sim* sim = mc_sim_from_xml(box_xml(0.05).c_str());
  std::vector<double> qacc(6, 0.0), out(MC_BALANCE_COUNT, -7);
  qacc[4] = NAN;
  EXPECT_EQ(mc_sim_balance(sim, qacc.data(), nullptr, 0, 0.01, out.data()), -1);
  EXPECT_NE(std::string(mc_last_error()).find("qacc 4 of 6 is not finite"), std::string::npos) << mc_last_error();
  EXPECT_EQ(out[0], -7);
  qacc[4] = 0;
  EXPECT_EQ(mc_sim_balance(sim, qacc.data(), nullptr, 0, INFINITY, out.data()), -1);
  mc_sim_free(sim);
  sim = mc_sim_from_xml(R"(<mujoco><worldbody><body><joint type="hinge"/><geom size=".1"/></body></worldbody></mujoco>)");
  ASSERT_NE(sim, nullptr) << mc_last_error();
  EXPECT_EQ(mc_sim_balance(sim, qacc.data(), nullptr, 0, 0.01, out.data()), -1);
  EXPECT_NE(std::string(mc_last_error()).find("not a free root"), std::string::npos);
  mc_sim_free(sim);
}

TEST(Balance, DistanceOutsideTheSupportPolygon) {
  const std::vector<double> square = {0, 0, 1, 0, 1, 1, 0, 1, 0.5, 0.5};  // an inner point too
  const double inside[2] = {0.25, 0.75}, edge[2] = {1, 0.5}, right[2] = {2, 0.5}, corner[2] = {-3, -4};
  EXPECT_EQ(mocon::distance_outside_hull(inside, square), 0.0);
  EXPECT_EQ(mocon::distance_outside_hull(edge, square), 0.0);
  EXPECT_DOUBLE_EQ(mocon::distance_outside_hull(right, square), 1.0);
  EXPECT_DOUBLE_EQ(mocon::distance_outside_hull(corner, square), 5.0);
  // a support of one foot edge (collinear points) or one point
  EXPECT_DOUBLE_EQ(mocon::distance_outside_hull(right, {0, 0, 1, 0, 0.5, 0}), std::hypot(1.0, 0.5));
  EXPECT_DOUBLE_EQ(mocon::distance_outside_hull(corner, {0, 0}), 5.0);
  EXPECT_TRUE(std::isinf(mocon::distance_outside_hull(inside, {})));
}

}  // namespace
