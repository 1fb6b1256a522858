#include "balance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mocon {
namespace {

struct P2 {
  double x, y;
};

double cross(const P2& o, const P2& a, const P2& b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

// Andrew's monotone chain: counter-clockwise, collinear points dropped.
std::vector<P2> hull_of(std::vector<P2> p) {
  std::sort(p.begin(), p.end(), [](const P2& a, const P2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  if (p.size() < 3) return p;
  std::vector<P2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); i++) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) k--;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) k--;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

double segment_distance(const P2& p, const P2& a, const P2& b) {
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  const double t = len2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

}  // namespace

double distance_outside_hull(const double p[2], std::vector<double> pts) {
  std::vector<P2> q;
  for (size_t i = 0; i + 1 < pts.size(); i += 2) q.push_back({pts[i], pts[i + 1]});
  if (q.empty()) return std::numeric_limits<double>::infinity();
  const std::vector<P2> h = hull_of(q);
  const P2 c{p[0], p[1]};
  bool inside = h.size() >= 3;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < h.size(); i++) {
    const P2& a = h[i];
    const P2& b = h[(i + 1) % h.size()];
    if (cross(a, b, c) < 0) inside = false;
    best = std::min(best, segment_distance(c, a, b));
  }
  return inside ? 0.0 : best;
}

namespace {

void add_support(const mjData* d, const std::vector<ContactPoint>& points, double height, std::vector<double>* out) {
  for (const ContactPoint& p : points) {
    double w[3];
    contact_point_world(d, p, w);
    if (w[2] - p.radius < height) {
      out->push_back(w[0]);
      out->push_back(w[1]);
    }
  }
}

}  // namespace

Balance frame_balance(mjModel* m, mjData* d, const double* qacc, const double* window, int n_window,
                      const std::vector<ContactPoint>& points, double height) {
  std::vector<double> support;
  if (n_window > 0) {
    const std::vector<double> qpos(d->qpos, d->qpos + m->nq);
    for (int i = 0; i < n_window; i++) {
      mju_copy(d->qpos, window + (size_t)i * m->nq, m->nq);
      mj_kinematics(m, d);
      add_support(d, points, height, &support);
    }
    mju_copy(d->qpos, qpos.data(), m->nq);
  }
  mju_copy(d->qacc, qacc, m->nv);
  const int flags = m->opt.disableflags;
  m->opt.disableflags |= mjDSBL_CONTACT;
  mj_inverse(m, d);
  m->opt.disableflags = flags;

  // free root: force in world coordinates, torque in the root body's frame
  // about the joint's anchor
  const double* force = d->qfrc_inverse;
  double torque[3], arm[3], moment[3];
  mju_rotVecMat(torque, d->qfrc_inverse + 3, d->xmat + 9 * m->jnt_bodyid[0]);
  mju_cross(arm, d->xanchor, force);
  mju_add3(moment, torque, arm);  // about the world origin

  Balance b{};
  b.weight_share = force[2] / (mj_getTotalmass(m) * mju_norm3(m->opt.gravity));
  if (!(b.weight_share >= kAirborneShare)) {
    b.cop[0] = b.cop[1] = b.outside = std::numeric_limits<double>::quiet_NaN();
    return b;
  }
  // the point of z = 0 about which the wrench has no horizontal moment
  b.cop[0] = -moment[1] / force[2];
  b.cop[1] = moment[0] / force[2];
  add_support(d, points, height, &support);  // mj_inverse posed the current qpos
  b.outside = distance_outside_hull(b.cop, support);
  return b;
}

}  // namespace mocon
