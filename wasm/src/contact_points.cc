#include "contact_points.h"

#include <cmath>

namespace mocon {

std::vector<ContactPoint> contact_points(const mjModel* m) {
  std::vector<ContactPoint> out;
  for (int g = 0; g < m->ngeom; g++) {
    const int body = m->geom_bodyid[g];
    if (body == 0) continue;
    const double* s = m->geom_size + 3 * g;
    auto add = [&](double x, double y, double z, double radius) {
      ContactPoint p{body, {0, 0, 0}, radius};
      const double local[3] = {x, y, z};
      mju_rotVecQuat(p.local, local, m->geom_quat + 4 * g);
      for (int a = 0; a < 3; a++) p.local[a] += m->geom_pos[3 * g + a];
      out.push_back(p);
    };
    switch (m->geom_type[g]) {
      case mjGEOM_SPHERE: add(0, 0, 0, s[0]); break;
      case mjGEOM_CAPSULE:
        for (int i = 0; i < 5; i++) add(0, 0, s[1] * (i / 2.0 - 1), s[0]);
        break;
      case mjGEOM_BOX:
        // every point of the 3 x 3 x 3 lattice but the centre: corners, edge
        // midpoints, face centres
        for (int i = -1; i <= 1; i++) {
          for (int j = -1; j <= 1; j++) {
            for (int k = -1; k <= 1; k++) {
              if (i || j || k) add(i * s[0], j * s[1], k * s[2], 0);
            }
          }
        }
        break;
      default: add(0, 0, 0, m->geom_rbound[g]); break;
    }
  }
  return out;
}

void contact_point_world(const mjData* d, const ContactPoint& p, double* out) {
  mju_rotVecMat(out, p.local, d->xmat + 9 * p.body);
  for (int a = 0; a < 3; a++) out[a] += d->xpos[3 * p.body + a];
}

double scene_clearance(const mjModel* m, mjData* d, const std::vector<ContactPoint>& points, const Sdf& sdf) {
  mj_kinematics(m, d);
  double lowest = INFINITY;
  for (const ContactPoint& p : points) {
    double x[3];
    contact_point_world(d, p, x);
    lowest = std::fmin(lowest, sdf.value(x, nullptr) - p.radius);
  }
  return lowest;
}

}  // namespace mocon
