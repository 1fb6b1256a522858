// The scene SDF part of the C ABI (mocon.h): build, describe, query.
#include <cmath>
#include <memory>
#include <string>

#include "mocon.h"
#include "mocon_error.h"
#include "sdf.h"

extern "C" {

mc_sdf* mc_sdf_build(const double* vertices, int n_vertices, const int* triangles, int n_triangles, int resolution,
                     double margin) {
  return mocon::guarded<mc_sdf*>(nullptr, [&]() -> mc_sdf* {
    std::string error;
    auto sdf = mocon::build_sdf({vertices, n_vertices, triangles, n_triangles}, resolution, margin, &error);
    if (!sdf) return mocon::fail<mc_sdf*>(nullptr, error);
    mocon::clear_error();
    return new mc_sdf{std::move(sdf)};
  });
}

void mc_sdf_free(mc_sdf* s) { delete s; }

void mc_sdf_info(const mc_sdf* s, double* out) {
  const mocon::Sdf& g = *s->sdf;
  for (int a = 0; a < 3; a++) {
    out[MC_SDF_NX + a] = g.n[a];
    out[MC_SDF_ORIGIN_X + a] = g.origin[a];
  }
  out[MC_SDF_SPACING] = g.h;
  out[MC_SDF_PEAK_BYTES] = (double)g.peak_bytes;
  out[MC_SDF_SEEDS] = g.seeds;
}

int mc_sdf_query(const mc_sdf* s, const double* points, int n, double* distances, double* gradients) {
  if (n < 0) return mocon::fail(-1, "mc_sdf_query: negative point count");
  for (int i = 0; i < 3 * n; i++) {
    if (!std::isfinite(points[i])) {
      return mocon::fail(-1, "mc_sdf_query: point " + std::to_string(i / 3) + " is not finite");
    }
  }
  for (int i = 0; i < n; i++) {
    distances[i] = s->sdf->value(points + 3 * i, gradients ? gradients + 3 * i : nullptr);
  }
  mocon::clear_error();
  return 0;
}

}  // extern "C"
