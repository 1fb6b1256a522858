// Watertight crossings of vertical lines (x_i, y_j) with a triangle mesh: the
// SDF's inside test and the sampling of terrain meshes into height fields.
#ifndef MOCON_VERTICAL_RAYS_H_
#define MOCON_VERTICAL_RAYS_H_

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "sdf.h"

namespace mocon {

// Sign of orient2d(a, b, p) with p moved by (eps, eps^2), so that no line
// passes through an edge or vertex. The edge is evaluated with its end points
// in one canonical order, so two triangles that share it get exactly opposite
// values: a line through a shared edge or vertex crosses exactly one of them.
inline int edge_sign(const double* a, const double* b, double px, double py, double* value) {
  const bool swap = a[0] > b[0] || (a[0] == b[0] && a[1] > b[1]);
  const double* s = swap ? b : a;
  const double* e = swap ? a : b;
  double v = (e[0] - s[0]) * (py - s[1]) - (e[1] - s[1]) * (px - s[0]);
  int sg = (v > 0) - (v < 0);
  if (sg == 0) {
    const double dy = -(e[1] - s[1]), dx = e[0] - s[0];
    sg = dy != 0 ? (dy > 0) - (dy < 0) : (dx > 0) - (dx < 0);
  }
  if (swap) {
    sg = -sg;
    v = -v;
  }
  *value = v;
  return sg;
}

// Calls fn(i * n[1] + j, orient, z) for every line x = origin[0] + i h,
// y = origin[1] + j h (0 <= i < n[0], 0 <= j < n[1]) that crosses triangle t,
// at height z; orient is +1 where the triangle faces up, -1 where down.
template <typename F>
void for_vertical_rays(const MeshView& m, int t, const double* origin, double h, const int* n, F&& fn) {
  const double* a = m.vertices + 3 * m.triangles[3 * t];
  const double* b = m.vertices + 3 * m.triangles[3 * t + 1];
  const double* c = m.vertices + 3 * m.triangles[3 * t + 2];
  const double area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  if (area == 0) return;  // seen edge-on from above: no line crosses it
  const int orient = area > 0 ? 1 : -1;
  int lo[2], hi[2];
  for (int ax = 0; ax < 2; ax++) {
    lo[ax] = std::max(0, (int)std::ceil((std::fmin(a[ax], std::fmin(b[ax], c[ax])) - origin[ax]) / h));
    hi[ax] = std::min(n[ax] - 1, (int)std::floor((std::fmax(a[ax], std::fmax(b[ax], c[ax])) - origin[ax]) / h));
  }
  const double zlo = std::fmin(a[2], std::fmin(b[2], c[2])), zhi = std::fmax(a[2], std::fmax(b[2], c[2]));
  for (int i = lo[0]; i <= hi[0]; i++) {
    const double x = origin[0] + i * h;
    for (int j = lo[1]; j <= hi[1]; j++) {
      const double y = origin[1] + j * h;
      double wa, wb, wc;
      if (edge_sign(b, c, x, y, &wa) != orient || edge_sign(c, a, x, y, &wb) != orient ||
          edge_sign(a, b, x, y, &wc) != orient) {
        continue;
      }
      const double sum = wa + wb + wc;
      const double z = sum != 0 ? (wa * a[2] + wb * b[2] + wc * c[2]) / sum : a[2];
      fn((size_t)i * n[1] + j, orient, std::fmin(zhi, std::fmax(zlo, z)));
    }
  }
}

}  // namespace mocon

#endif  // MOCON_VERTICAL_RAYS_H_
