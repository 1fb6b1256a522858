// Points on the character's collision shapes at which the scene SDF is read:
// the kinematic refinement's interaction term and the reference's lift onto
// the scene. A shape touches the scene where sdf(point) - radius reaches 0.
#ifndef MOCON_CONTACT_POINTS_H_
#define MOCON_CONTACT_POINTS_H_

#include <vector>

#include <mujoco/mujoco.h>

#include "sdf.h"

namespace mocon {

struct ContactPoint {
  int body;
  double local[3];  // in the body frame
  double radius;    // of the shape around the point (0 on box surfaces)
};

// For every geom not on the world body: a sphere's centre; 5 points along a
// capsule's axis; a box's 8 corners, 12 edge midpoints and 6 face centres.
std::vector<ContactPoint> contact_points(const mjModel* m);

// World position of a point for the body poses in d (after mj_kinematics).
void contact_point_world(const mjData* d, const ContactPoint& p, double* out);

// min over the points of sdf(point) - radius for the current qpos: how far
// the body is above the scene (negative: how deep it is in it).
double scene_clearance(const mjModel* m, mjData* d, const std::vector<ContactPoint>& points, const Sdf& sdf);

}  // namespace mocon

#endif  // MOCON_CONTACT_POINTS_H_
