// The scene part of the C ABI (mocon.h): describe, mesh, character in a
// scene, clearance of a character above the scene's SDF.
#include <cstring>
#include <memory>
#include <string>

#include "character.h"
#include "contact_points.h"
#include "mocon.h"
#include "mocon_error.h"
#include "scene.h"
#include "sdf.h"
#include "sim.h"

namespace {

mc_scene* wrap(mocon::Scene&& s) {
  auto out = new mc_scene{std::make_shared<const mocon::Scene>(std::move(s))};
  mocon::clear_error();
  return out;
}

}  // namespace

extern "C" {

mc_scene* mc_scene_create(const double* desc, int n) {
  return mocon::guarded<mc_scene*>(nullptr, [&]() -> mc_scene* {
    mocon::Scene s;
    std::string error;
    if (!mocon::parse_scene(desc, n, &s, &error)) return mocon::fail<mc_scene*>(nullptr, error);
    return wrap(std::move(s));
  });
}

mc_scene* mc_scene_from_terrain(const double* vertices, int n_vertices, const int* triangles, int n_triangles,
                                double spacing) {
  return mocon::guarded<mc_scene*>(nullptr, [&]() -> mc_scene* {
    mocon::Scene s;
    std::string error;
    if (!mocon::terrain_scene({vertices, n_vertices, triangles, n_triangles}, spacing, &s, &error)) {
      return mocon::fail<mc_scene*>(nullptr, error);
    }
    return wrap(std::move(s));
  });
}

void mc_scene_free(mc_scene* s) { delete s; }

int mc_scene_description_size(const mc_scene* s) { return (int)mocon::scene_description(*s->scene).size(); }

void mc_scene_description(const mc_scene* s, double* out) {
  const std::vector<double> d = mocon::scene_description(*s->scene);
  std::memcpy(out, d.data(), d.size() * sizeof(double));
}

void mc_scene_mesh_size(const mc_scene* s, const double* floor_center, double floor_half, int* out) {
  std::vector<double> v;
  std::vector<int> t;
  mocon::scene_mesh(*s->scene, floor_center, floor_half, &v, &t);
  out[0] = (int)(v.size() / 3);
  out[1] = (int)(t.size() / 3);
}

void mc_scene_mesh(const mc_scene* s, const double* floor_center, double floor_half, double* vertices, int* triangles) {
  std::vector<double> v;
  std::vector<int> t;
  mocon::scene_mesh(*s->scene, floor_center, floor_half, &v, &t);
  std::memcpy(vertices, v.data(), v.size() * sizeof(double));
  std::memcpy(triangles, t.data(), t.size() * sizeof(int));
}

mc_character* mc_character_build_in_scene(const double* joints, int n_values, const double* options,
                                          const mc_scene* scene) {
  if (!scene) return mocon::fail<mc_character*>(nullptr, "mc_character_build_in_scene: scene is NULL");
  return mocon::build_character_handle(joints, n_values, options, scene->scene);
}

double mc_sim_scene_clearance(mc_sim* sim, const mc_sdf* sdf) {
  return mocon::scene_clearance(sim->m, sim->d, mocon::contact_points(sim->m), *sdf->sdf);
}

}  // extern "C"
