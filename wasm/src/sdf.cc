// Scene SDF build. Exact distance to every triangle for all 256^3 samples is
// far beyond 2 s, so the build is, in order:
//  1. Narrow band: every sample within r = 1.5 h of a triangle gets its exact
//     distance and closest triangle (a "seed"). Every point of the surface
//     has a sample within (sqrt(3)/2) h < r, so the seeds cover the surface.
//  2. Exact Euclidean feature transform of the seed samples (separable, one
//     lower envelope of parabolas per grid line and axis, Felzenszwalb and
//     Huttenlocher 2012): every sample learns its nearest seed.
//  3. Every sample's distance is its exact distance to its nearest seed's
//     triangle; the sign comes from the winding number of a ray along +z.
// One grid of 32-bit cells carries the whole build: float distances in the
// band, then seed / feature indices, then the final float distances, so the
// build holds little more than the float32 grid itself.
#include "sdf.h"

#include "vertical_rays.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

namespace mocon {
namespace {

// A cell during the build is one of: a float distance (band pass), a seed
// (flag | triangle), the grid coordinates of its nearest seed packed into 10
// bits per axis (shifts, not divisions, in the hot loops), or kNone.
constexpr uint32_t kSeedFlag = 0x80000000u;
constexpr uint32_t kNone = 0x7FFFFFFFu;
// Seed cells read as floats are negative denormals (exponent bits zero) as
// long as the triangle index fits in 23 bits; the final pass relies on it.
constexpr int kMaxTriangles = (1 << 23) - 1;
constexpr double kMaxCoordinate = 1e4;  // metres: anything larger is not a scene in metres
constexpr double kInf = std::numeric_limits<double>::infinity();
// Band radius in voxels. sqrt(3)/2 would cover the surface; 1.5 makes the
// field exact over three voxels around it, where contacts are decided and
// gradients matter most (measured: gradient direction within 11 degrees
// instead of 25, for 15 % more build time; docs/scenes.md).
constexpr double kBandRadius = 1.5;

uint32_t bits_of(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}
float float_of(uint32_t u) {
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
uint32_t pack(int i, int j, int k) { return (uint32_t)i << 20 | (uint32_t)j << 10 | (uint32_t)k; }
int packed_i(uint32_t c) { return (int)(c >> 20); }
int packed_j(uint32_t c) { return (int)(c >> 10) & 1023; }
int packed_k(uint32_t c) { return (int)c & 1023; }
bool is_seed(uint32_t c) { return (c & kSeedFlag) && (c & 0x7F800000u) == 0; }

double dot3(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

double point_segment_distance(const double* p, const double* a, const double* b) {
  const double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double ap[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
  const double len2 = dot3(ab, ab);
  const double t = len2 > 0 ? std::fmin(1.0, std::fmax(0.0, dot3(ap, ab) / len2)) : 0.0;
  const double d[3] = {ap[0] - t * ab[0], ap[1] - t * ab[1], ap[2] - t * ab[2]};
  return std::sqrt(dot3(d, d));
}

double point_distance(const double* p, const double* a) {
  const double d[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
  return std::sqrt(dot3(d, d));
}

struct Grid {
  Sdf& g;
  size_t nk, njk, total;
  explicit Grid(Sdf& s) : g(s), nk(s.n[2]), njk((size_t)s.n[1] * s.n[2]), total((size_t)s.n[0] * s.n[1] * s.n[2]) {}
  size_t index(int i, int j, int k) const { return i * njk + j * nk + k; }
  void position(size_t u, double* p) const {
    const int k = (int)(u % nk), j = (int)((u / nk) % g.n[1]), i = (int)(u / njk);
    p[0] = g.origin[0] + i * g.h;
    p[1] = g.origin[1] + j * g.h;
    p[2] = g.origin[2] + k * g.h;
  }
};

const double* corner(const MeshView& m, int t, int c) { return m.vertices + 3 * m.triangles[3 * t + c]; }

// Calls fn(cell index, sample position) for every sample within r of the
// triangle (and a few more): its bounding box grown by r, cut down to the
// slab of half-width r around its plane along the plane's dominant axis.
template <typename F>
void for_band(const Sdf& g, const Grid& grid, const double* a, const double* b, const double* c, double r, F&& fn) {
  int lo[3], hi[3];
  for (int ax = 0; ax < 3; ax++) {
    const double mn = std::fmin(a[ax], std::fmin(b[ax], c[ax])) - r;
    const double mx = std::fmax(a[ax], std::fmax(b[ax], c[ax])) + r;
    lo[ax] = std::max(0, (int)std::ceil((mn - g.origin[ax]) / g.h));
    hi[ax] = std::min(g.n[ax] - 1, (int)std::floor((mx - g.origin[ax]) / g.h));
    if (lo[ax] > hi[ax]) return;
  }
  const double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double nrm[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
  const double len = std::sqrt(dot3(nrm, nrm));
  int ax = 0;
  for (int q = 1; q < 3; q++) {
    if (std::fabs(nrm[q]) > std::fabs(nrm[ax])) ax = q;
  }
  const int u = (ax + 1) % 3, v = (ax + 2) % 3;
  const bool flat = len > 0 && std::fabs(nrm[ax]) > 0;
  const double half = flat ? r * len / std::fabs(nrm[ax]) : 0;
  const double offset = dot3(nrm, a);
  int idx[3];
  double p[3];
  for (idx[u] = lo[u]; idx[u] <= hi[u]; idx[u]++) {
    p[u] = g.origin[u] + idx[u] * g.h;
    for (idx[v] = lo[v]; idx[v] <= hi[v]; idx[v]++) {
      p[v] = g.origin[v] + idx[v] * g.h;
      int klo = lo[ax], khi = hi[ax];
      if (flat) {
        const double t0 = (offset - nrm[u] * p[u] - nrm[v] * p[v]) / nrm[ax];
        klo = std::max(klo, (int)std::ceil((t0 - half - g.origin[ax]) / g.h));
        khi = std::min(khi, (int)std::floor((t0 + half - g.origin[ax]) / g.h));
      }
      for (idx[ax] = klo; idx[ax] <= khi; idx[ax]++) {
        p[ax] = g.origin[ax] + idx[ax] * g.h;
        fn(grid.index(idx[0], idx[1], idx[2]), p);
      }
    }
  }
}

// Exact band in one pass over the triangles: a band cell holds its closest
// triangle and that distance quantised to the bits the triangle index leaves
// free, (distance, triangle) compared as one integer, so the closest wins and
// ties go to the first triangle in mesh order. Then the band becomes seeds.
int mark_seeds(const MeshView& m, Sdf& g, const Grid& grid, double r) {
  uint32_t* cells = g.cells.get();
  int tbits = 1;
  while ((1 << tbits) <= m.nt) tbits++;
  const uint32_t tmask = (1u << tbits) - 1;
  const double levels = (double)((1u << (31 - tbits)) - 1);
  std::fill(cells, cells + grid.total, kNone);
  for (int t = 0; t < m.nt; t++) {
    const double *a = corner(m, t, 0), *b = corner(m, t, 1), *c = corner(m, t, 2);
    for_band(g, grid, a, b, c, r, [&](size_t u, const double* p) {
      const double d = point_triangle_distance(p, a, b, c);
      if (d > r) return;
      const uint32_t key = (uint32_t)(d / r * levels) << tbits | (uint32_t)t;
      if (key < cells[u]) cells[u] = key;
    });
  }
  int seeds = 0;
  for (size_t u = 0; u < grid.total; u++) {
    if (cells[u] != kNone) {
      cells[u] = kSeedFlag | (cells[u] & tmask);
      seeds++;
    }
  }
  return seeds;
}

// The nearest seed of each sample along one line: lower envelope of the
// parabolas (p - q)^2 + g[q] (Felzenszwalb and Huttenlocher), argmin in arg.
struct Envelope {
  std::vector<int> v;
  std::vector<double> z;
  void run(const double* g, int n, int* arg) {
    if ((int)v.size() < n) {
      v.resize(n);
      z.resize(n + 1);
    }
    int m = 0;
    for (int q = 0; q < n; q++) {
      if (!(g[q] < kInf)) continue;
      const double fq = g[q] + (double)q * q;
      double s = -kInf;
      while (m > 0) {
        const int r = v[m - 1];
        s = (fq - (g[r] + (double)r * r)) / (2.0 * (q - r));
        if (s <= z[m - 1]) {
          m--;
        } else {
          break;
        }
      }
      if (m == 0) s = -kInf;
      v[m] = q;
      z[m] = s;
      z[m + 1] = kInf;
      m++;
    }
    if (m == 0) {
      std::fill(arg, arg + n, -1);
      return;
    }
    int j = 0;
    for (int p = 0; p < n; p++) {
      while (z[j + 1] < p) j++;
      arg[p] = v[j];
    }
  }
};

uint32_t feature_of(uint32_t cell, uint32_t own) { return (cell & kSeedFlag) ? own : cell; }

// Feature transform of the seeds: afterwards every non-seed cell holds the
// packed coordinates of its nearest seed (Euclidean, in samples). Seeds keep their
// flag and triangle: their nearest seed is themselves.
void feature_transform(Sdf& g, const Grid& grid) {
  uint32_t* cells = g.cells.get();
  const int n0 = g.n[0], n1 = g.n[1], n2 = g.n[2];
  const int nmax = std::max(n0, std::max(n1, n2));
  std::vector<double> gl(nmax);
  std::vector<int> arg(nmax);
  std::vector<uint32_t> fl(nmax);
  Envelope env;

  // along z (contiguous): nearest seed on the line, ties to the lower k
  for (int i = 0; i < n0; i++) {
    for (int j = 0; j < n1; j++) {
      uint32_t* line = cells + grid.index(i, j, 0);
      int last = -1;
      for (int k = 0; k < n2; k++) {
        if (line[k] & kSeedFlag) last = k;
        arg[k] = last;
      }
      int next = -1;
      for (int k = n2 - 1; k >= 0; k--) {
        if (line[k] & kSeedFlag) {
          next = k;
          continue;
        }
        int best = arg[k];
        if (next >= 0 && (best < 0 || next - k < k - best)) best = next;
        line[k] = best < 0 ? kNone : pack(i, j, best);
      }
    }
  }
  // along y, then along x, each over one slab of lines (j, k) or (i, k) at a
  // time so the strided lines stay in cache; the squared distance of the
  // axes done so far is the height of each parabola
  auto slab_pass = [&](uint32_t* slab, int n, uint32_t own_base, uint32_t own_stride, auto&& height) {
    for (int k = 0; k < n2; k++) {
      for (int q = 0; q < n; q++) {
        const uint32_t c = slab[(size_t)q * n2 + k];
        fl[q] = feature_of(c, own_base + q * own_stride + (uint32_t)k);
        gl[q] = fl[q] == kNone ? kInf : height(fl[q], k);
      }
      env.run(gl.data(), n, arg.data());
      for (int p = 0; p < n; p++) {
        uint32_t& c = slab[(size_t)p * n2 + k];
        if (!(c & kSeedFlag)) c = arg[p] < 0 ? kNone : fl[arg[p]];
      }
    }
  };
  for (int i = 0; i < n0; i++) {
    slab_pass(cells + grid.index(i, 0, 0), n1, pack(i, 0, 0), pack(0, 1, 0), [&](uint32_t f, int k) {
      const double dk = packed_k(f) - k;
      return dk * dk;
    });
  }
  std::vector<uint32_t> slab((size_t)n0 * n2);
  for (int j = 0; j < n1; j++) {
    for (int i = 0; i < n0; i++) std::memcpy(&slab[(size_t)i * n2], cells + grid.index(i, j, 0), n2 * sizeof(uint32_t));
    slab_pass(slab.data(), n0, pack(0, j, 0), pack(1, 0, 0), [&](uint32_t f, int k) {
      const double dk = packed_k(f) - k;
      const double dj = packed_j(f) - j;
      return dk * dk + dj * dj;
    });
    for (int i = 0; i < n0; i++) std::memcpy(cells + grid.index(i, j, 0), &slab[(size_t)i * n2], n2 * sizeof(uint32_t));
  }
}

// Crossings of the vertical sample lines with the mesh: per (i, j) column,
// sign * (1 + height in samples), the sign +1 where the triangle faces up.
struct Crossings {
  std::vector<uint32_t> start;  // n0 * n1 + 1 offsets
  std::vector<float> value;

  void build(const MeshView& m, const Sdf& g) {
    const size_t columns = (size_t)g.n[0] * g.n[1];
    start.assign(columns + 1, 0);
    for (int t = 0; t < m.nt; t++) for_vertical_rays(m, t, g.origin, g.h, g.n, [&](size_t col, int, double) { start[col + 1]++; });
    for (size_t c = 0; c < columns; c++) start[c + 1] += start[c];
    value.assign(start[columns], 0.0f);
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (int t = 0; t < m.nt; t++) {
      for_vertical_rays(m, t, g.origin, g.h, g.n, [&](size_t col, int orient, double z) {
        value[fill[col]++] = (float)(orient * (1.0 + (z - g.origin[2]) / g.h));
      });
    }
  }

  size_t bytes() const { return start.capacity() * sizeof(uint32_t) + value.capacity() * sizeof(float); }

  // inside[k] for the samples of one column: the winding number of the ray
  // from the sample up to +infinity is non-zero. Non-zero rather than odd so
  // overlapping closed parts (a box standing in a floor slab) stay inside,
  // and an open terrain sheet makes everything below it inside.
  void column_inside(size_t col, int n2, std::vector<float>* scratch, std::vector<char>* inside) const {
    scratch->assign(value.begin() + start[col], value.begin() + start[col + 1]);
    std::sort(scratch->begin(), scratch->end(), [](float x, float y) { return std::fabs(x) > std::fabs(y); });
    int winding = 0;
    size_t next = 0;
    for (int k = n2 - 1; k >= 0; k--) {
      while (next < scratch->size() && std::fabs((*scratch)[next]) - 1.0f > (float)k) {
        winding += (*scratch)[next] > 0 ? 1 : -1;
        next++;
      }
      (*inside)[k] = winding != 0;
    }
  }
};

// Final distances, signed: non-seed cells first (they read their seed's
// triangle, which seeds still hold), then the seeds themselves.
void resolve_distances(const MeshView& m, Sdf& g, const Grid& grid, const Crossings& cross) {
  uint32_t* cells = g.cells.get();
  std::vector<float> scratch;
  std::vector<char> inside(g.n[2]);
  for (int pass = 0; pass < 2; pass++) {
    for (int i = 0; i < g.n[0]; i++) {
      for (int j = 0; j < g.n[1]; j++) {
        cross.column_inside((size_t)i * g.n[1] + j, g.n[2], &scratch, &inside);
        uint32_t* line = cells + grid.index(i, j, 0);
        double p[3] = {g.origin[0] + i * g.h, g.origin[1] + j * g.h, 0};
        uint32_t last_seed = kNone;
        int t = 0;
        for (int k = 0; k < g.n[2]; k++) {
          const uint32_t c = line[k];
          if (pass == 0) {
            if (c & kSeedFlag) continue;
            // far from the surface long runs share one seed
            if (c != last_seed) t = (int)(cells[grid.index(packed_i(c), packed_j(c), packed_k(c))] & ~kSeedFlag);
            last_seed = c;
          } else {
            if (!is_seed(c)) continue;
            t = (int)(c & ~kSeedFlag);
          }
          p[2] = g.origin[2] + k * g.h;
          const double d = point_triangle_distance(p, corner(m, t, 0), corner(m, t, 1), corner(m, t, 2));
          line[k] = bits_of((float)(inside[k] ? -d : d));
        }
      }
    }
  }
}

}  // namespace

std::string validate_mesh(const MeshView& m) {
  if (m.nt <= 0 || !m.triangles) return "the mesh has no triangles";
  if (m.nv <= 0 || !m.vertices) return "the mesh has no vertices";
  if (m.nt > kMaxTriangles) return "at most " + std::to_string(kMaxTriangles) + " triangles, got " + std::to_string(m.nt);
  static const char* kAxis[] = {"x", "y", "z"};
  for (int v = 0; v < m.nv; v++) {
    for (int a = 0; a < 3; a++) {
      const double x = m.vertices[3 * v + a];
      if (!std::isfinite(x)) return "vertex " + std::to_string(v) + " has a non-finite " + kAxis[a];
      if (std::fabs(x) > kMaxCoordinate) {
        return "vertex " + std::to_string(v) + " " + kAxis[a] + " = " + std::to_string(x) +
               " is beyond 10 km (coordinates must be metres)";
      }
    }
  }
  for (int t = 0; t < m.nt; t++) {
    for (int c = 0; c < 3; c++) {
      const int v = m.triangles[3 * t + c];
      if (v < 0 || v >= m.nv) {
        return "triangle " + std::to_string(t) + " refers to vertex " + std::to_string(v) + ", but the mesh has " +
               std::to_string(m.nv) + " vertices";
      }
    }
  }
  return "";
}

namespace {

std::string validate(const MeshView& m, int resolution, double margin) {
  if (std::string why = validate_mesh(m); !why.empty()) return "sdf: " + why;
  if (resolution < 4 || resolution > kSdfMaxResolution) {
    return "sdf: resolution must be 4.." + std::to_string(kSdfMaxResolution) + ", got " + std::to_string(resolution);
  }
  if (!std::isfinite(margin) || margin < 0 || margin > kMaxCoordinate) {
    return "sdf: margin must be a finite number of metres >= 0, got " + std::to_string(margin);
  }
  return "";
}

}  // namespace

double point_triangle_distance(const double* p, const double* a, const double* b, const double* c) {
  // Voronoi regions of the vertices, edges and face (barycentric tests).
  const double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double ac[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double ap[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
  const double d1 = dot3(ab, ap), d2 = dot3(ac, ap);
  if (d1 <= 0 && d2 <= 0) return point_distance(p, a);
  const double bp[3] = {p[0] - b[0], p[1] - b[1], p[2] - b[2]};
  const double d3 = dot3(ab, bp), d4 = dot3(ac, bp);
  if (d3 >= 0 && d4 <= d3) return point_distance(p, b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return point_segment_distance(p, a, b);
  const double cp[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
  const double d5 = dot3(ab, cp), d6 = dot3(ac, cp);
  if (d6 >= 0 && d5 <= d6) return point_distance(p, c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return point_segment_distance(p, a, c);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return point_segment_distance(p, b, c);
  const double denom = va + vb + vc;
  if (!(denom > 0)) {  // degenerate (zero-area) triangle: it is its edges
    return std::fmin(point_segment_distance(p, a, b),
                     std::fmin(point_segment_distance(p, b, c), point_segment_distance(p, a, c)));
  }
  const double v = vb / denom, w = vc / denom;
  const double q[3] = {a[0] + ab[0] * v + ac[0] * w, a[1] + ab[1] * v + ac[1] * w, a[2] + ab[2] * v + ac[2] * w};
  return point_distance(p, q);
}

std::unique_ptr<Sdf> build_sdf(const MeshView& m, int resolution, double margin, std::string* error) {
  if (std::string why = validate(m, resolution, margin); !why.empty()) {
    *error = why;
    return nullptr;
  }
  double lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};
  for (int t = 0; t < m.nt; t++) {
    for (int c = 0; c < 3; c++) {
      const double* v = corner(m, t, c);
      for (int a = 0; a < 3; a++) {
        lo[a] = std::fmin(lo[a], v[a] - margin);
        hi[a] = std::fmax(hi[a], v[a] + margin);
      }
    }
  }
  const double longest = std::fmax(hi[0] - lo[0], std::fmax(hi[1] - lo[1], hi[2] - lo[2]));
  if (!(longest > 1e-6)) {
    *error = "sdf: the mesh and margin span less than a micrometre; give a margin > 0";
    return nullptr;
  }
  auto g = std::make_unique<Sdf>();
  g->h = longest / (resolution - 1);
  for (int a = 0; a < 3; a++) {
    g->n[a] = std::max(2, std::min(resolution, (int)std::ceil((hi[a] - lo[a]) / g->h - 1e-9) + 1));
    g->origin[a] = 0.5 * (lo[a] + hi[a]) - 0.5 * (g->n[a] - 1) * g->h;
  }
  Grid grid(*g);
  g->cells.reset(new uint32_t[grid.total]);
  const size_t grid_bytes = grid.total * sizeof(uint32_t);

  g->seeds = mark_seeds(m, *g, grid, kBandRadius * g->h);
  if (g->seeds == 0) {
    *error = "sdf: no sample lies near the mesh (degenerate mesh)";
    return nullptr;
  }
  feature_transform(*g, grid);
  Crossings cross;
  cross.build(m, *g);
  const size_t line_bytes = 5 * sizeof(double) * std::max(g->n[0], std::max(g->n[1], g->n[2]));
  g->peak_bytes = grid_bytes + cross.bytes() + line_bytes;
  resolve_distances(m, *g, grid, cross);
  return g;
}

float Sdf::at(int i, int j, int k) const { return float_of(cells[((size_t)i * n[1] + j) * n[2] + k]); }

double Sdf::value(const double* p, double* grad) const {
  int i0[3];
  double f[3], c[3], out2 = 0;
  bool clamped[3];
  for (int a = 0; a < 3; a++) {
    const double x = (p[a] - origin[a]) / h;
    const double xc = std::fmin((double)(n[a] - 1), std::fmax(0.0, x));
    clamped[a] = xc != x;
    c[a] = origin[a] + xc * h;
    out2 += (p[a] - c[a]) * (p[a] - c[a]);
    i0[a] = std::min((int)xc, n[a] - 2);
    f[a] = xc - i0[a];
  }
  double v[2][2][2];
  for (int di = 0; di < 2; di++) {
    for (int dj = 0; dj < 2; dj++) {
      for (int dk = 0; dk < 2; dk++) v[di][dj][dk] = at(i0[0] + di, i0[1] + dj, i0[2] + dk);
    }
  }
  // interpolate along z, then y, then x, keeping the partial derivatives
  double vz[2][2], dz[2][2];
  for (int di = 0; di < 2; di++) {
    for (int dj = 0; dj < 2; dj++) {
      vz[di][dj] = v[di][dj][0] + f[2] * (v[di][dj][1] - v[di][dj][0]);
      dz[di][dj] = v[di][dj][1] - v[di][dj][0];
    }
  }
  double vy[2], dyz[2], dyy[2];
  for (int di = 0; di < 2; di++) {
    vy[di] = vz[di][0] + f[1] * (vz[di][1] - vz[di][0]);
    dyy[di] = vz[di][1] - vz[di][0];
    dyz[di] = dz[di][0] + f[1] * (dz[di][1] - dz[di][0]);
  }
  double value = vy[0] + f[0] * (vy[1] - vy[0]);
  const double outside = std::sqrt(out2);
  value += outside;
  if (grad) {
    grad[0] = (vy[1] - vy[0]) / h;
    grad[1] = (dyy[0] + f[0] * (dyy[1] - dyy[0])) / h;
    grad[2] = (dyz[0] + f[0] * (dyz[1] - dyz[0])) / h;
    for (int a = 0; a < 3; a++) {
      if (clamped[a]) grad[a] = outside > 0 ? (p[a] - c[a]) / outside : 0;
    }
  }
  return value;
}

}  // namespace mocon
