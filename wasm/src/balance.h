// Dynamic balance of one frame of a motion: the zero-moment-point test of
// legged locomotion (Vukobratovic & Borovac, IJHR 2004). Inverse dynamics
// gives the external wrench the motion needs; on a flat floor that wrench
// can only come from the feet if its centre of pressure lies on the support.
#ifndef MOCON_BALANCE_H_
#define MOCON_BALANCE_H_

#include <vector>

#include <mujoco/mujoco.h>

#include "contact_points.h"

namespace mocon {

struct Balance {
  double weight_share;  // vertical ground force needed / body weight
  double cop[2];        // centre of pressure on z = 0 (world x, y)
  // distance of the centre of pressure from the support polygon (m): 0 on
  // it, +inf when the motion needs support and nothing is near the floor,
  // NaN when it needs less than kAirborneShare of its weight (a hop: the
  // centre of pressure means nothing)
  double outside;
};

constexpr double kAirborneShare = 0.1;

// For qpos and qvel in d and the given qacc (nv). The model's first joint
// must be a free root; contacts are switched off during the inverse dynamics
// so the whole external wrench appears on it. The support is the convex
// hull of the points within `height` of z = 0 (ContactPoint radius
// included) in the current qpos and in each of the n_window qpos of
// `window` (n_window x nq): accelerations from finite differences average
// the frames they span, and the feet may change within them. d's qpos is
// left as it was. Not for the sampler's hot loop: it allocates.
Balance frame_balance(mjModel* m, mjData* d, const double* qacc, const double* window, int n_window,
                      const std::vector<ContactPoint>& points, double height);

// Distance of p from the convex hull of pts (xy pairs): 0 inside or on it.
double distance_outside_hull(const double p[2], std::vector<double> pts);

}  // namespace mocon

#endif  // MOCON_BALANCE_H_
