// Native tests of the scene SDF: values against analytic distances (box,
// sphere, open terrain sheet, overlapping boxes), gradient directions, the
// point-triangle distance, and bad meshes rejected with clear errors.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mocon.h"
#include "../../wasm/src/sdf.h"

namespace {

struct Mesh {
  std::vector<double> v;
  std::vector<int> t;
  int nv() const { return (int)v.size() / 3; }
  int nt() const { return (int)t.size() / 3; }
  int add(double x, double y, double z) {
    v.insert(v.end(), {x, y, z});
    return nv() - 1;
  }
};

// Axis-aligned box, outward-facing triangles.
void add_box(Mesh* m, const double* c, const double* h) {
  const int base = m->nv();
  for (int i = 0; i < 8; i++) {
    m->add(c[0] + (i & 1 ? h[0] : -h[0]), c[1] + (i & 2 ? h[1] : -h[1]), c[2] + (i & 4 ? h[2] : -h[2]));
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m->t.insert(m->t.end(), {base + q[0], base + q[1], base + q[2], base + q[0], base + q[2], base + q[3]});
  }
}

// UV sphere with vertices on the sphere.
Mesh sphere(const double* c, double r, int rings, int segments) {
  Mesh m;
  const int top = m.add(c[0], c[1], c[2] + r);
  for (int i = 1; i < rings; i++) {
    const double th = M_PI * i / rings;
    for (int j = 0; j < segments; j++) {
      const double ph = 2 * M_PI * j / segments;
      m.add(c[0] + r * std::sin(th) * std::cos(ph), c[1] + r * std::sin(th) * std::sin(ph), c[2] + r * std::cos(th));
    }
  }
  const int bottom = m.add(c[0], c[1], c[2] - r);
  auto ring = [&](int i, int j) { return 1 + (i - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; j++) m.t.insert(m.t.end(), {top, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i + 1 < rings; i++) {
    for (int j = 0; j < segments; j++) {
      m.t.insert(m.t.end(), {ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  }
  for (int j = 0; j < segments; j++) m.t.insert(m.t.end(), {bottom, ring(rings - 1, j + 1), ring(rings - 1, j)});
  return m;
}

double box_distance(const double* p, const double* c, const double* h) {
  double q[3], out = 0, in = -1e9;
  for (int a = 0; a < 3; a++) {
    q[a] = std::fabs(p[a] - c[a]) - h[a];
    out += std::fmax(q[a], 0.0) * std::fmax(q[a], 0.0);
    in = std::fmax(in, q[a]);
  }
  return std::sqrt(out) + std::fmin(in, 0.0);
}

struct Built {
  mc_sdf* sdf;
  double info[MC_SDF_INFO_COUNT];
  explicit Built(const Mesh& m, int res = 64, double margin = 0.2)
      : sdf(mc_sdf_build(m.v.data(), m.nv(), m.t.data(), m.nt(), res, margin)) {
    if (sdf) mc_sdf_info(sdf, info);
  }
  ~Built() { mc_sdf_free(sdf); }
  double h() const { return info[MC_SDF_SPACING]; }
  // a uniformly random point inside the grid
  void random_point(std::mt19937* rng, double* p) const {
    for (int a = 0; a < 3; a++) {
      std::uniform_real_distribution<double> u(0, (info[MC_SDF_NX + a] - 1) * h());
      p[a] = info[MC_SDF_ORIGIN_X + a] + u(*rng);
    }
  }
  double query(const double* p, double* g = nullptr) const {
    double d;
    EXPECT_EQ(mc_sdf_query(sdf, p, 1, &d, g), 0) << mc_last_error();
    return d;
  }
};

TEST(Sdf, BoxMatchesAnalyticDistanceWithinHalfAVoxel) {
  Mesh m;
  const double c[3] = {0.3, -0.2, 0.4}, h[3] = {0.5, 0.3, 0.2};
  add_box(&m, c, h);
  Built b(m);
  ASSERT_NE(b.sdf, nullptr) << mc_last_error();
  EXPECT_EQ(b.info[MC_SDF_NX], 64);
  std::mt19937 rng(1);
  double worst = 0;
  for (int s = 0; s < 20000; s++) {
    double p[3];
    b.random_point(&rng, p);
    worst = std::fmax(worst, std::fabs(b.query(p) - box_distance(p, c, h)));
  }
  EXPECT_LE(worst, 0.5 * b.h()) << "voxel " << b.h();
  // inside is negative, outside positive
  EXPECT_LT(b.query(c), -0.19);
  const double above[3] = {c[0], c[1], c[2] + h[2] + 0.1};
  EXPECT_NEAR(b.query(above), 0.1, 1e-6);
}

TEST(Sdf, SphereMatchesAnalyticDistanceWithinHalfAVoxel) {
  const double c[3] = {0, 0, 1}, r = 0.6;
  const Mesh m = sphere(c, r, 64, 128);
  Built b(m);
  ASSERT_NE(b.sdf, nullptr) << mc_last_error();
  // the faceted mesh lies inside the sphere by at most its sagitta
  const double sagitta = r * (1 - std::cos(M_PI / 64));
  std::mt19937 rng(2);
  double worst = 0;
  for (int s = 0; s < 20000; s++) {
    double p[3];
    b.random_point(&rng, p);
    const double exact = std::sqrt((p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]) +
                                   (p[2] - c[2]) * (p[2] - c[2])) - r;
    worst = std::fmax(worst, std::fabs(b.query(p) - exact));
  }
  EXPECT_LE(worst, 0.5 * b.h() + sagitta) << "voxel " << b.h();
}

TEST(Sdf, GradientPointsAwayFromTheSurface) {
  const double c[3] = {0, 0, 0}, r = 0.5;
  const Mesh m = sphere(c, r, 48, 96);
  Built b(m);
  ASSERT_NE(b.sdf, nullptr) << mc_last_error();
  std::mt19937 rng(3);
  int checked = 0, near = 0;
  for (int s = 0; s < 20000; s++) {
    double p[3], g[3];
    b.random_point(&rng, p);
    const double dist = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    if (dist < 0.2) continue;  // near the centre the direction is ill-defined
    b.query(p, g);
    const double gn = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    const double cosine = (g[0] * p[0] + g[1] * p[1] + g[2] * p[2]) / (gn * dist);
    // within the exact band (and the cells that reach into it) the gradient
    // is that of the faceted sphere; farther out, nearest-seed distances
    // are a fraction of a voxel off, which the gradient sees (docs/scenes.md)
    if (std::fabs(dist - r) < 0.6 * b.h()) {
      EXPECT_GT(cosine, 0.99) << dist;
      EXPECT_NEAR(gn, 1.0, 0.1) << dist;
      near++;
    } else {
      EXPECT_GT(cosine, 0.93) << dist;
      EXPECT_NEAR(gn, 1.0, 0.4) << dist;
    }
    checked++;
  }
  EXPECT_GT(checked, 16000);
  EXPECT_GT(near, 500);
  // beyond the grid the field keeps growing away from it
  double far[3] = {5, 0, 0}, g[3];
  EXPECT_NEAR(b.query(far, g), 4.5, 0.05);
  EXPECT_NEAR(g[0], 1.0, 1e-9);
}

TEST(Sdf, OpenTerrainSheetIsInsideBelow) {
  // a bumpy height field z = 0.1 sin(x) cos(y), upward-facing, no bottom
  Mesh m;
  const int n = 40;
  auto z = [](double x, double y) { return 0.1 * std::sin(3 * x) * std::cos(2 * y); };
  for (int i = 0; i <= n; i++) {
    for (int j = 0; j <= n; j++) m.add(-1 + 2.0 * i / n, -1 + 2.0 * j / n, z(-1 + 2.0 * i / n, -1 + 2.0 * j / n));
  }
  for (int i = 0; i < n; i++) {
    for (int j = 0; j < n; j++) {
      const int a = i * (n + 1) + j, b = a + n + 1;
      m.t.insert(m.t.end(), {a, b, b + 1, a, b + 1, a + 1});
    }
  }
  Built b(m, 96, 0.3);
  ASSERT_NE(b.sdf, nullptr) << mc_last_error();
  for (double x : {-0.7, 0.0, 0.45}) {
    for (double dz : {-0.15, -0.05, 0.05, 0.2}) {
      const double p[3] = {x, 0.3, z(x, 0.3) + dz};
      const double d = b.query(p);
      EXPECT_EQ(d < 0, dz < 0) << x << " " << dz << " " << d;
      EXPECT_LE(std::fabs(d), std::fabs(dz) + 0.5 * b.h());
    }
  }
}

TEST(Sdf, OverlappingBoxesAreOneSolid) {
  // a step standing in a floor slab: the overlap is inside both (winding 2)
  Mesh m;
  const double c1[3] = {0, 0, -0.1}, h1[3] = {1, 1, 0.1}, c2[3] = {0.2, 0, 0.05}, h2[3] = {0.3, 0.3, 0.2};
  add_box(&m, c1, h1);
  add_box(&m, c2, h2);
  Built b(m, 64, 0.2);
  ASSERT_NE(b.sdf, nullptr) << mc_last_error();
  std::mt19937 rng(4);
  for (int s = 0; s < 5000; s++) {
    double p[3];
    b.random_point(&rng, p);
    const double exact = std::fmin(box_distance(p, c1, h1), box_distance(p, c2, h2));
    if (exact > 0.05 || exact < -0.05) EXPECT_EQ(b.query(p) < 0, exact < 0);
  }
  const double overlap[3] = {0.2, 0, -0.05};
  EXPECT_LT(b.query(overlap), 0);
}

TEST(Sdf, PointTriangleDistanceRegions) {
  const double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, 1, 0};
  const double face[3] = {0.2, 0.2, 0.5}, edge[3] = {0.5, -1, 0}, vert[3] = {2, 0, 1}, hyp[3] = {1, 1, 0};
  EXPECT_DOUBLE_EQ(mocon::point_triangle_distance(face, a, b, c), 0.5);
  EXPECT_DOUBLE_EQ(mocon::point_triangle_distance(edge, a, b, c), 1.0);
  EXPECT_DOUBLE_EQ(mocon::point_triangle_distance(vert, a, b, c), std::sqrt(2.0));
  EXPECT_NEAR(mocon::point_triangle_distance(hyp, a, b, c), std::sqrt(0.5), 1e-15);
  // a triangle collapsed to a segment, and to a point
  const double p[3] = {0.5, 1, 0};
  EXPECT_DOUBLE_EQ(mocon::point_triangle_distance(p, a, b, b), 1.0);
  EXPECT_DOUBLE_EQ(mocon::point_triangle_distance(p, a, a, a), std::sqrt(1.25));
}

TEST(Sdf, SameInputSameBits) {
  Mesh m;
  const double c[3] = {0, 0, 0}, h[3] = {0.4, 0.2, 0.3};
  add_box(&m, c, h);
  Built b1(m, 32), b2(m, 32);
  std::mt19937 rng(5);
  for (int s = 0; s < 1000; s++) {
    double p[3];
    b1.random_point(&rng, p);
    EXPECT_EQ(b1.query(p), b2.query(p));
  }
}

std::string build_error(const Mesh& m, int res = 32, double margin = 0.1) {
  mc_sdf* s = mc_sdf_build(m.v.data(), m.nv(), m.t.data(), m.nt(), res, margin);
  EXPECT_EQ(s, nullptr);
  mc_sdf_free(s);
  return mc_last_error();
}

TEST(Sdf, BadMeshesAreRejectedWithClearErrors) {
  Mesh box;
  const double c[3] = {0, 0, 0}, h[3] = {1, 1, 1};
  add_box(&box, c, h);

  EXPECT_EQ(build_error(Mesh{}), "sdf: the mesh has no triangles");
  Mesh nan = box;
  nan.v[3 * 5 + 1] = std::nan("");
  EXPECT_EQ(build_error(nan), "sdf: vertex 5 has a non-finite y");
  Mesh inf = box;
  inf.v[0] = INFINITY;
  EXPECT_EQ(build_error(inf), "sdf: vertex 0 has a non-finite x");
  Mesh far = box;
  far.v[2] = 1e6;
  EXPECT_NE(build_error(far).find("beyond 10 km"), std::string::npos);
  Mesh out = box;
  out.t[3 * 4 + 2] = 8;
  EXPECT_EQ(build_error(out), "sdf: triangle 4 refers to vertex 8, but the mesh has 8 vertices");
  Mesh neg = box;
  neg.t[0] = -1;
  EXPECT_EQ(build_error(neg), "sdf: triangle 0 refers to vertex -1, but the mesh has 8 vertices");
  EXPECT_EQ(build_error(box, 3), "sdf: resolution must be 4..512, got 3");
  EXPECT_EQ(build_error(box, 1000), "sdf: resolution must be 4..512, got 1000");
  EXPECT_NE(build_error(box, 32, -1).find("margin"), std::string::npos);
  EXPECT_NE(build_error(box, 32, std::nan("")).find("margin"), std::string::npos);
  Mesh point;
  point.add(0, 0, 0);
  point.t = {0, 0, 0};
  EXPECT_NE(build_error(point, 32, 0).find("micrometre"), std::string::npos);
  // a failed build leaves the module usable
  mc_sdf* ok = mc_sdf_build(box.v.data(), box.nv(), box.t.data(), box.nt(), 16, 0.1);
  ASSERT_NE(ok, nullptr) << mc_last_error();
  EXPECT_STREQ(mc_last_error(), "");
  const double bad[3] = {0, NAN, 0};
  double d;
  EXPECT_EQ(mc_sdf_query(ok, bad, 1, &d, nullptr), -1);
  EXPECT_EQ(std::string(mc_last_error()), "mc_sdf_query: point 0 is not finite");
  mc_sdf_free(ok);
}

}  // namespace
