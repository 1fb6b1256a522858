#include "scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "vertical_rays.h"

namespace mocon {
namespace {

constexpr int kMaxBoxes = 10000;
constexpr int kMaxHeightSamples = 1024;  // per axis
constexpr double kMaxExtent = 1e4;       // metres
constexpr double kHfieldBase = 0.1;      // metres of solid under the lowest sample (MuJoCo needs > 0)

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

bool bad(std::string* error, const std::string& msg) {
  *error = "scene: " + msg;
  return false;
}

bool finite_within(double v, double limit) { return std::isfinite(v) && std::fabs(v) <= limit; }

// Reads count(int) at desc[*at], checking it is a whole number in [lo, hi].
bool read_count(const double* desc, int n, int* at, int lo, int hi, const char* what, int* out, std::string* error) {
  if (*at >= n) return bad(error, std::string("description ends before ") + what);
  const double v = desc[(*at)++];
  if (!(v >= lo && v <= hi) || v != std::floor(v)) {
    return bad(error, std::string(what) + " must be a whole number in [" + std::to_string(lo) + ", " +
                          std::to_string(hi) + "], got " + num(v));
  }
  *out = (int)v;
  return true;
}

double terrain_min(const HeightField& t) { return *std::min_element(t.z.begin(), t.z.end()); }
double terrain_max(const HeightField& t) { return *std::max_element(t.z.begin(), t.z.end()); }
double terrain_x(const HeightField& t, int c) { return t.center[0] - t.half[0] + 2 * t.half[0] * c / (t.ncol - 1); }
double terrain_y(const HeightField& t, int r) { return t.center[1] - t.half[1] + 2 * t.half[1] * r / (t.nrow - 1); }

}  // namespace

bool parse_scene(const double* d, int n, Scene* s, std::string* error) {
  *s = Scene{};
  int at = 0;
  if (n < 1 || !d) return bad(error, "the description is empty");
  s->floor_z = d[at++];
  if (!finite_within(s->floor_z, kMaxExtent)) return bad(error, "floor height must be finite metres, got " + num(s->floor_z));
  int boxes;
  if (!read_count(d, n, &at, 0, kMaxBoxes, "the box count", &boxes, error)) return false;
  static const char* kAxis[] = {"x", "y", "z"};
  for (int b = 0; b < boxes; b++) {
    if (at + 7 > n) return bad(error, "description ends inside box " + std::to_string(b));
    SceneBox box;
    for (int a = 0; a < 3; a++) {
      box.center[a] = d[at + a];
      box.half[a] = d[at + 3 + a];
      if (!finite_within(box.center[a], kMaxExtent)) {
        return bad(error, "box " + std::to_string(b) + " centre " + kAxis[a] + " must be finite metres, got " + num(box.center[a]));
      }
      if (!(box.half[a] >= 1e-3 && box.half[a] <= kMaxExtent)) {
        return bad(error, "box " + std::to_string(b) + " half size " + kAxis[a] + " must be 1 mm..10 km, got " + num(box.half[a]));
      }
    }
    box.yaw = d[at + 6];
    if (!std::isfinite(box.yaw)) return bad(error, "box " + std::to_string(b) + " yaw is not finite");
    s->boxes.push_back(box);
    at += 7;
  }
  int has_terrain;
  if (!read_count(d, n, &at, 0, 1, "the terrain flag", &has_terrain, error)) return false;
  if (has_terrain) {
    if (at + 4 > n) return bad(error, "description ends inside the terrain header");
    HeightField& t = s->terrain;
    for (int a = 0; a < 2; a++) {
      t.center[a] = d[at + a];
      t.half[a] = d[at + 2 + a];
      if (!finite_within(t.center[a], kMaxExtent)) return bad(error, std::string("terrain centre ") + kAxis[a] + " is not finite metres");
      if (!(t.half[a] >= 1e-3 && t.half[a] <= kMaxExtent)) {
        return bad(error, std::string("terrain half size ") + kAxis[a] + " must be 1 mm..10 km, got " + num(t.half[a]));
      }
    }
    at += 4;
    if (!read_count(d, n, &at, 2, kMaxHeightSamples, "terrain rows", &t.nrow, error)) return false;
    if (!read_count(d, n, &at, 2, kMaxHeightSamples, "terrain columns", &t.ncol, error)) return false;
    const int samples = t.nrow * t.ncol;
    if (at + samples > n) {
      return bad(error, "terrain has " + std::to_string(t.nrow) + " x " + std::to_string(t.ncol) + " samples but " +
                            std::to_string(n - at) + " heights follow");
    }
    t.z.assign(d + at, d + at + samples);
    for (int i = 0; i < samples; i++) {
      if (!finite_within(t.z[i], kMaxExtent)) return bad(error, "terrain height " + std::to_string(i) + " is not finite metres");
    }
    at += samples;
  }
  if (at != n) return bad(error, std::to_string(n - at) + " values left over after the description");
  return true;
}

bool terrain_scene(const MeshView& mesh, double spacing, Scene* s, std::string* error) {
  *s = Scene{};
  if (std::string why = validate_mesh(mesh); !why.empty()) return bad(error, "terrain mesh: " + why);
  if (!(spacing >= 1e-3 && spacing <= 10)) return bad(error, "terrain spacing must be 1 mm..10 m, got " + num(spacing));
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int t = 0; t < mesh.nt; t++) {
    for (int c = 0; c < 3; c++) {
      const double* v = mesh.vertices + 3 * mesh.triangles[3 * t + c];
      for (int a = 0; a < 3; a++) {
        lo[a] = std::fmin(lo[a], v[a]);
        hi[a] = std::fmax(hi[a], v[a]);
      }
    }
  }
  int count[2];
  for (int a = 0; a < 2; a++) {
    count[a] = (int)std::ceil((hi[a] - lo[a]) / spacing - 1e-9) + 1;
    if (count[a] > kMaxHeightSamples) {
      return bad(error, "terrain mesh spans " + num(hi[a] - lo[a]) + " m; at " + num(spacing) + " m spacing that is more than " +
                            std::to_string(kMaxHeightSamples) + " samples (give a larger spacing)");
    }
    count[a] = std::max(count[a], 2);
  }
  HeightField& f = s->terrain;
  f.ncol = count[0];
  f.nrow = count[1];
  for (int a = 0; a < 2; a++) {
    f.half[a] = 0.5 * (count[a] - 1) * spacing;
    f.center[a] = lo[a] + f.half[a];
  }
  // highest crossing per vertical line (for_vertical_rays indexes x-major)
  std::vector<double> top((size_t)f.ncol * f.nrow, -INFINITY);
  const double origin[2] = {lo[0], lo[1]};
  const int n[2] = {f.ncol, f.nrow};
  for (int t = 0; t < mesh.nt; t++) {
    for_vertical_rays(mesh, t, origin, spacing, n, [&](size_t line, int, double z) { top[line] = std::fmax(top[line], z); });
  }
  f.z.resize(top.size());
  for (int c = 0; c < f.ncol; c++) {
    for (int r = 0; r < f.nrow; r++) {
      const double z = top[(size_t)c * f.nrow + r];
      f.z[(size_t)r * f.ncol + c] = std::isfinite(z) ? z : lo[2];
    }
  }
  s->floor_z = lo[2];
  return true;
}

std::vector<double> scene_description(const Scene& s) {
  std::vector<double> d = {s.floor_z, (double)s.boxes.size()};
  for (const SceneBox& b : s.boxes) {
    d.insert(d.end(), {b.center[0], b.center[1], b.center[2], b.half[0], b.half[1], b.half[2], b.yaw});
  }
  const HeightField& t = s.terrain;
  d.push_back(t.nrow ? 1 : 0);
  if (t.nrow) {
    d.insert(d.end(), {t.center[0], t.center[1], t.half[0], t.half[1], (double)t.nrow, (double)t.ncol});
    d.insert(d.end(), t.z.begin(), t.z.end());
  }
  return d;
}

std::string scene_assets_xml(const Scene& s) {
  const HeightField& t = s.terrain;
  if (t.nrow == 0) return "";
  const double range = std::fmax(terrain_max(t) - terrain_min(t), 1e-3);
  return "  <asset><hfield name=\"terrain\" nrow=\"" + std::to_string(t.nrow) + "\" ncol=\"" + std::to_string(t.ncol) +
         "\" size=\"" + num(t.half[0]) + " " + num(t.half[1]) + " " + num(range) + " " + num(kHfieldBase) +
         "\"/></asset>\n";
}

std::string scene_geoms_xml(const Scene& s) {
  std::string x = "    <geom name=\"floor\" type=\"plane\" size=\"0 0 1\" pos=\"0 0 " + num(s.floor_z) +
                  "\" rgba=\"0.9 0.9 0.9 1\"/>\n";
  for (size_t b = 0; b < s.boxes.size(); b++) {
    const SceneBox& o = s.boxes[b];
    x += "    <geom name=\"scene_box" + std::to_string(b) + "\" type=\"box\" size=\"" + num(o.half[0]) + " " +
         num(o.half[1]) + " " + num(o.half[2]) + "\" pos=\"" + num(o.center[0]) + " " + num(o.center[1]) + " " +
         num(o.center[2]) + "\" euler=\"0 0 " + num(o.yaw) + "\" rgba=\"0.75 0.75 0.8 1\"/>\n";
  }
  if (s.terrain.nrow) {
    x += "    <geom name=\"terrain\" type=\"hfield\" hfield=\"terrain\" pos=\"" + num(s.terrain.center[0]) + " " +
         num(s.terrain.center[1]) + " " + num(terrain_min(s.terrain)) + "\" rgba=\"0.75 0.75 0.8 1\"/>\n";
  }
  return x;
}

void scene_fill_model(const Scene& s, mjModel* m) {
  const HeightField& t = s.terrain;
  if (t.nrow == 0 || m->nhfield < 1) return;
  const double lo = terrain_min(t), range = std::fmax(terrain_max(t) - lo, 1e-3);
  float* data = m->hfield_data + m->hfield_adr[0];
  for (size_t i = 0; i < t.z.size(); i++) data[i] = (float)((t.z[i] - lo) / range);
}

void scene_mesh(const Scene& s, const double* floor_center, double floor_half, std::vector<double>* v,
                std::vector<int>* tri) {
  v->clear();
  tri->clear();
  auto vertex = [&](double x, double y, double z) {
    v->insert(v->end(), {x, y, z});
    return (int)(v->size() / 3 - 1);
  };
  auto quad = [&](int a, int b, int c, int d) { tri->insert(tri->end(), {a, b, c, a, c, d}); };
  // ground: rectangles counter-clockwise seen from above, so they face up
  const double z0 = s.floor_z;
  auto ground = [&](double x0, double y0, double x1, double y1) {
    if (x1 > x0 && y1 > y0) quad(vertex(x0, y0, z0), vertex(x1, y0, z0), vertex(x1, y1, z0), vertex(x0, y1, z0));
  };
  const double X0 = floor_center[0] - floor_half, X1 = floor_center[0] + floor_half;
  const double Y0 = floor_center[1] - floor_half, Y1 = floor_center[1] + floor_half;
  const HeightField& t = s.terrain;
  if (t.nrow) {
    // a hole under the height field: a ground face inside its solid would be
    // a surface the SDF measures to. The hole's edges are the field's own
    // (axis-aligned, exactly equal coordinates), so rays stay watertight.
    const double tx0 = std::fmax(X0, terrain_x(t, 0)), tx1 = std::fmin(X1, terrain_x(t, t.ncol - 1));
    const double ty0 = std::fmax(Y0, terrain_y(t, 0)), ty1 = std::fmin(Y1, terrain_y(t, t.nrow - 1));
    ground(X0, Y0, tx0, Y1);
    ground(tx1, Y0, X1, Y1);
    ground(tx0, Y0, tx1, ty0);
    ground(tx0, ty1, tx1, Y1);
  } else {
    ground(X0, Y0, X1, Y1);
  }
  for (const SceneBox& b : s.boxes) {
    const double c = std::cos(b.yaw), sn = std::sin(b.yaw);
    const int base = (int)(v->size() / 3);
    for (int i = 0; i < 8; i++) {
      const double lx = i & 1 ? b.half[0] : -b.half[0], ly = i & 2 ? b.half[1] : -b.half[1];
      vertex(b.center[0] + c * lx - sn * ly, b.center[1] + sn * lx + c * ly, b.center[2] + (i & 4 ? b.half[2] : -b.half[2]));
    }
    const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : faces) quad(base + f[0], base + f[1], base + f[2], base + f[3]);
  }
  if (t.nrow) {
    const int base = (int)(v->size() / 3);
    for (int r = 0; r < t.nrow; r++) {
      for (int c = 0; c < t.ncol; c++) vertex(terrain_x(t, c), terrain_y(t, r), t.z[(size_t)r * t.ncol + c]);
    }
    auto at = [&](int r, int c) { return base + r * t.ncol + c; };
    // the diagonal MuJoCo's height field uses, (r, c) to (r + 1, c + 1)
    for (int r = 0; r + 1 < t.nrow; r++) {
      for (int c = 0; c + 1 < t.ncol; c++) quad(at(r, c), at(r, c + 1), at(r + 1, c + 1), at(r + 1, c));
    }
    // walls down to the ground: vertical, so they change distances near the
    // edges but no vertical ray (and so no inside test) ever crosses them
    auto wall = [&](int r0, int c0, int r1, int c1) {
      const int a = at(r0, c0), b = at(r1, c1);
      const int a0 = vertex((*v)[3 * a], (*v)[3 * a + 1], z0), b0 = vertex((*v)[3 * b], (*v)[3 * b + 1], z0);
      quad(a, b, b0, a0);
    };
    for (int c = 0; c + 1 < t.ncol; c++) {
      wall(0, c, 0, c + 1);
      wall(t.nrow - 1, c, t.nrow - 1, c + 1);
    }
    for (int r = 0; r + 1 < t.nrow; r++) {
      wall(r, 0, r + 1, 0);
      wall(r, t.ncol - 1, r + 1, t.ncol - 1);
    }
  }
}

}  // namespace mocon
