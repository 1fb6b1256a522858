// Scene signed distance field (Neural MoCon, Huang et al., CVPR 2022,
// supplementary Sec. 1.6): a uniform grid of cubic
// voxels over a triangle mesh's bounds plus a margin, negative inside, with
// trilinear interpolation and its gradient. See docs/scenes.md for the method
// (exact narrow band, exact Euclidean feature transform, winding-number sign).
#ifndef MOCON_SDF_H_
#define MOCON_SDF_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace mocon {

// A triangle mesh owned by the caller: nv vertices (x y z), nt triangles of
// three vertex indices each.
struct MeshView {
  const double* vertices;
  int nv;
  const int* triangles;
  int nt;
};

struct Sdf {
  int n[3] = {0, 0, 0};   // samples per axis (x, y, z)
  double origin[3] = {};  // world position of sample (0, 0, 0)
  double h = 0;           // sample spacing, metres (the same on every axis)
  // n[0] * n[1] * n[2] float32 values, index (i * n[1] + j) * n[2] + k. Kept as
  // raw bits because the build uses the same cells for integer bookkeeping
  // before they hold distances (one grid of memory in all, see sdf.cc).
  std::unique_ptr<uint32_t[]> cells;
  size_t peak_bytes = 0;  // the most this build held at once (grid + scratch)
  int seeds = 0;          // voxels of the exact narrow band

  float at(int i, int j, int k) const;
  // Interpolated signed distance at p; grad (3, may be null) its gradient.
  // Outside the grid: the value at the nearest grid point plus the distance
  // to it (never less than the true distance).
  double value(const double* p, double* grad) const;
};

// Largest grid: 512 samples on the longest axis (512^3 float32 = 512 MiB).
constexpr int kSdfMaxResolution = 512;

// Builds the field. resolution = samples along the longest axis of the
// bounds; margin = metres added on every side. nullptr with the reason in
// *error for an empty mesh, a non-finite vertex, an index out of range, bad
// resolution or margin.
std::unique_ptr<Sdf> build_sdf(const MeshView& mesh, int resolution, double margin, std::string* error);

// "" for a usable mesh, else what is wrong: no triangles, a non-finite or
// far-off (> 10 km) vertex, an index out of range.
std::string validate_mesh(const MeshView& mesh);

// Distance from p to triangle (a, b, c), degenerate triangles included.
double point_triangle_distance(const double* p, const double* a, const double* b, const double* c);

}  // namespace mocon

// What an mc_sdf handle is (mocon.h keeps it opaque).
struct mc_sdf {
  std::unique_ptr<mocon::Sdf> sdf;
};

#endif  // MOCON_SDF_H_
