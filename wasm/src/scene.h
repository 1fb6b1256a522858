// Scenes the character stands in: a ground plane, boxes (the presets:
// stairs, a box, a slope) and a height field (terrain meshes; MuJoCo would
// use a mesh geom's convex hull, so non-convex terrain becomes an hfield).
// One description gives the MJCF geoms the simulator collides with and the
// triangle mesh the SDF and the viewer use, so all three see the same ground.
#ifndef MOCON_SCENE_H_
#define MOCON_SCENE_H_

#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "sdf.h"

namespace mocon {

struct SceneBox {
  double center[3];
  double half[3];
  double yaw;  // radians about +z
};

struct HeightField {
  double center[2] = {0, 0};  // of the field in the world x-y plane
  double half[2] = {0, 0};    // half extents along x and y
  int nrow = 0, ncol = 0;     // rows along y, columns along x (MuJoCo's layout)
  std::vector<double> z;      // nrow x ncol absolute heights, metres
};

struct Scene {
  double floor_z = 0;  // height of the ground plane
  std::vector<SceneBox> boxes;
  HeightField terrain;  // nrow == 0: none
};

// The flat description the C ABI carries (mocon.h, mc_scene_create):
//   [floor_z, B, B x (cx cy cz hx hy hz yaw), T, T ? (cx cy hx hy nrow ncol, nrow*ncol heights) : ()]
// Returns false, with the field that is wrong in *error.
bool parse_scene(const double* desc, int n, Scene* scene, std::string* error);

// A terrain mesh sampled into a height field with `spacing` metres between
// samples (the highest surface on each vertical line; lines that miss the
// mesh get its lowest height); the ground plane goes under its lowest point.
bool terrain_scene(const MeshView& mesh, double spacing, Scene* scene, std::string* error);

// The flat description of a scene (parse_scene's input).
std::vector<double> scene_description(const Scene& scene);

// "<asset>...</asset>" for the height field ("" without one), and the world
// geoms: the plane named "floor", then the boxes, then the height field.
std::string scene_assets_xml(const Scene& scene);
std::string scene_geoms_xml(const Scene& scene);

// Writes the height field's samples into a model compiled from that MJCF
// (MuJoCo 2.2.2's MJCF has no attribute for elevation data).
void scene_fill_model(const Scene& scene, mjModel* m);

// The scene as triangles facing out of the solid: the ground plane as a
// square of half-size floor_half around floor_center (x, y) with a hole under
// the height field, boxes, the height field's top with walls down to the
// ground plane. (A box's bottom face lies on the ground, inside the solid:
// deep inside a box near its bottom the SDF sees that face.)
void scene_mesh(const Scene& scene, const double* floor_center, double floor_half, std::vector<double>* vertices,
                std::vector<int>* triangles);

}  // namespace mocon

// What an mc_scene handle is (mocon.h keeps it opaque).
struct mc_scene {
  std::shared_ptr<const mocon::Scene> scene;
};

#endif  // MOCON_SCENE_H_
