// Native tests of scenes: descriptions and their errors, a character standing
// on a box, terrain meshes as height fields, the scene mesh and its SDF.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "mocon.h"
#include "../../wasm/src/sim.h"

namespace {

std::string create_error(const std::vector<double>& d) {
  mc_scene* s = mc_scene_create(d.data(), (int)d.size());
  EXPECT_EQ(s, nullptr);
  mc_scene_free(s);
  return mc_last_error();
}

TEST(Scene, BadDescriptionsNameTheField) {
  EXPECT_EQ(create_error({}), "scene: the description is empty");
  EXPECT_EQ(create_error({NAN, 0, 0}), "scene: floor height must be finite metres, got nan");
  EXPECT_EQ(create_error({0, 1.5, 0}), "scene: the box count must be a whole number in [0, 10000], got 1.5");
  EXPECT_EQ(create_error({0, 1, 1, 0, 0.1}), "scene: description ends inside box 0");
  EXPECT_EQ(create_error({0, 1, 1, 0, 0.1, 0.5, -0.5, 0.1, 0, 0}),
            "scene: box 0 half size y must be 1 mm..10 km, got -0.5");
  EXPECT_EQ(create_error({0, 0, 2}), "scene: the terrain flag must be a whole number in [0, 1], got 2");
  EXPECT_EQ(create_error({0, 0, 1, 0, 0, 1, 1, 2, 2, 0, 0, 0}), "scene: terrain has 2 x 2 samples but 3 heights follow");
  EXPECT_EQ(create_error({0, 0, 0, 7}), "scene: 1 values left over after the description");
}

TEST(Scene, DescriptionRoundTrips) {
  const std::vector<double> d = {0.01, 1, 1, 2, 0.1, 0.5, 0.6, 0.1, 0.3, 1, 0, 0, 1, 1, 2, 3, 0, 0.1, 0.2, 0, 0.1, 0.2};
  mc_scene* s = mc_scene_create(d.data(), (int)d.size());
  ASSERT_NE(s, nullptr) << mc_last_error();
  ASSERT_EQ(mc_scene_description_size(s), (int)d.size());
  std::vector<double> back(d.size());
  mc_scene_description(s, back.data());
  EXPECT_EQ(back, d);
  mc_scene_free(s);
}

// Lowest point of the character's feet (foot boxes) after `seconds` of PD
// control at the rest pose, standing at (x, y) with the root raised by lift.
double feet_after(mc_scene* scene, double x, double lift, double seconds) {
  double opt[MC_OPT_COUNT];
  mc_character_default_options(opt);
  opt[MC_OPT_GAIN_SCALE] = 2;  // stands by itself (docs/character.md)
  mc_character* ch = mc_character_build_in_scene(nullptr, 0, opt, scene);
  EXPECT_NE(ch, nullptr) << mc_last_error();
  mc_sim* sim = mc_sim_from_character(ch);
  sim->d->qpos[0] = x;
  sim->d->qpos[2] += lift;
  mj_forward(sim->m, sim->d);
  EXPECT_EQ(mc_sim_control_step(sim, (int)std::lround(seconds * 240)), 0) << mc_last_error();
  const double low = mc_sim_lowest_point(sim);
  mc_sim_free(sim);
  mc_character_free(ch);
  return low;
}

TEST(Scene, CharacterStandsOnABox) {
  // a 0.2 m high box 2 m long under x = 0..2
  const std::vector<double> d = {0, 1, 1, 0, 0.1, 1, 1, 0.1, 0, 0};
  mc_scene* s = mc_scene_create(d.data(), (int)d.size());
  ASSERT_NE(s, nullptr) << mc_last_error();
  EXPECT_NEAR(feet_after(s, 1.0, 0.21, 0.5), 0.2, 0.015);   // on the box
  EXPECT_NEAR(feet_after(s, -1.5, 0.01, 0.5), 0.0, 0.015);  // beside it, on the ground
  mc_scene_free(s);
}

// The SDF of the scene's mesh, the ground a square of half-size `half` around the origin.
mc_sdf* scene_sdf(const mc_scene* s, double half, int resolution, double margin) {
  int size[2];
  const double centre[2] = {0, 0};
  mc_scene_mesh_size(s, centre, half, size);
  std::vector<double> v(3 * size[0]);
  std::vector<int> t(3 * size[1]);
  mc_scene_mesh(s, centre, half, v.data(), t.data());
  return mc_sdf_build(v.data(), size[0], t.data(), size[1], resolution, margin);
}

// A terrain mesh: z = 0.1 x on [-2, 2]^2, 8 x 8 quads.
struct Ramp {
  std::vector<double> v;
  std::vector<int> t;
  Ramp() {
    for (int i = 0; i <= 8; i++) {
      for (int j = 0; j <= 8; j++) v.insert(v.end(), {-2 + 0.5 * i, -2 + 0.5 * j, 0.1 * (-2 + 0.5 * i)});
    }
    for (int i = 0; i < 8; i++) {
      for (int j = 0; j < 8; j++) {
        const int a = i * 9 + j, b = a + 9;
        t.insert(t.end(), {a, b, b + 1, a, b + 1, a + 1});
      }
    }
  }
};

TEST(Scene, TerrainMeshBecomesAHeightField) {
  Ramp r;
  mc_scene* s = mc_scene_from_terrain(r.v.data(), (int)r.v.size() / 3, r.t.data(), (int)r.t.size() / 3, 0.05);
  ASSERT_NE(s, nullptr) << mc_last_error();
  // the character stands on the ramp where it is 0.1 m high
  EXPECT_NEAR(feet_after(s, 1.0, 0.3, 0.4), 0.1, 0.03);
  // its mesh's SDF is ~0 on the ramp and grows above it
  mc_sdf* sdf = scene_sdf(s, 3, 128, 0.3);
  ASSERT_NE(sdf, nullptr) << mc_last_error();
  const double normal = 1 / std::sqrt(1.01);  // distance per metre of height above the ramp
  for (double x : {-1.3, 0.2, 1.1}) {
    const double p[6] = {x, 0.4, 0.1 * x + 0.2, x, 0.4, 0.1 * x - 0.05};
    double dist[2];
    ASSERT_EQ(mc_sdf_query(sdf, p, 2, dist, nullptr), 0);
    EXPECT_NEAR(dist[0], 0.2 * normal, 0.01) << x;
    EXPECT_NEAR(dist[1], -0.05 * normal, 0.01) << x;
  }
  mc_sdf_free(sdf);
  mc_scene_free(s);

  std::vector<int> bad = r.t;
  bad[7] = 1000;
  EXPECT_EQ(mc_scene_from_terrain(r.v.data(), (int)r.v.size() / 3, bad.data(), (int)bad.size() / 3, 0.05), nullptr);
  EXPECT_EQ(std::string(mc_last_error()), "scene: terrain mesh: triangle 2 refers to vertex 1000, but the mesh has 81 vertices");
  EXPECT_EQ(mc_scene_from_terrain(r.v.data(), (int)r.v.size() / 3, r.t.data(), (int)r.t.size() / 3, 0.001), nullptr);
  EXPECT_NE(std::string(mc_last_error()).find("more than 1024 samples"), std::string::npos);
}

TEST(Scene, ClearanceAboveTheFloor) {
  const std::vector<double> d = {0, 0, 0};
  mc_scene* s = mc_scene_create(d.data(), (int)d.size());
  ASSERT_NE(s, nullptr);
  mc_character* ch = mc_character_build_in_scene(nullptr, 0, nullptr, s);
  mc_sim* sim = mc_sim_from_character(ch);
  mc_sdf* sdf = scene_sdf(s, 2, 64, 1.0);
  // the rest pose stands on z = 0; raised 5 cm it is 5 cm clear; sunk 3 cm, -3 cm
  EXPECT_NEAR(mc_sim_scene_clearance(sim, sdf), 0, 1e-6);
  EXPECT_NEAR(mc_sim_scene_clearance(sim, sdf), mc_sim_lowest_point(sim), 1e-6);
  sim->d->qpos[2] += 0.05;
  EXPECT_NEAR(mc_sim_scene_clearance(sim, sdf), 0.05, 1e-6);
  sim->d->qpos[2] -= 0.08;
  EXPECT_NEAR(mc_sim_scene_clearance(sim, sdf), -0.03, 1e-6);
  mc_sdf_free(sdf);
  mc_sim_free(sim);
  mc_character_free(ch);
  mc_scene_free(s);
}

}  // namespace
