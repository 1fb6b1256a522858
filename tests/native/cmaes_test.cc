// Native tests of CMA-ES's box bounds: a sample outside is drawn again (up to
// max_resamples), axes of zero width are pinned to their value and never
// cause a resampling, and the search still converges inside the box.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "../../wasm/src/cmaes.h"

namespace {

double sphere(const double* x, int n, const double* target) {
  double f = 0;
  for (int i = 0; i < n; i++) f += (x[i] - target[i]) * (x[i] - target[i]);
  return f;
}

struct Outcome {
  long clamped;
  int free_dims;
  std::vector<double> mean, std;
};

// 51-D sphere around `target`, generations of 6 from the mean `start` on
// every axis, Table 3-like bounds: [-1.5, 1.5] except axes 2, 11 and 29 (a
// knee's and the neck's z), fixed at 0.
Outcome optimise(const std::vector<double>& target, double start, int generations, std::vector<double>* all) {
  const int n = 51;
  std::vector<double> lo(n, -1.5), hi(n, 1.5), x0(n, start);
  for (int i : {2, 11, 29}) lo[i] = hi[i] = 0.0;
  mocon::CmaesOptions o;
  o.dim = n;
  o.population = 6;
  o.seed = 7;
  mocon::Cmaes es(o, x0.data(), 0.3, lo.data(), hi.data());
  std::vector<double> xs(6 * n), fit(6);
  for (int g = 0; g < generations; g++) {
    es.Ask(xs.data());
    if (all) all->insert(all->end(), xs.begin(), xs.end());
    for (int k = 0; k < 6; k++) fit[k] = sphere(xs.data() + k * n, n, target.data());
    es.Tell(fit.data());
  }
  std::vector<double> sd(n);
  es.StdDev(sd.data());
  return {es.clamped(), es.free_dims(), std::vector<double>(es.mean(), es.mean() + n), sd};
}

TEST(Cmaes, ZeroWidthAxesArePinnedAndDoNotForceClamping) {
  std::vector<double> target(51, 0.2);
  std::vector<double> all;
  const Outcome r = optimise(target, 0.0, 100, &all);
  // sigma 0.3 in a box of half-width 1.5: a resampling always finds a sample
  // inside; the fixed axes must not make every sample "outside"
  EXPECT_EQ(r.clamped, 0);
  for (size_t j = 0; j < all.size(); j++) {
    const int i = (int)(j % 51);
    if (i == 2 || i == 11 || i == 29) {
      ASSERT_EQ(all[j], 0.0) << "axis " << i;
    } else {
      ASSERT_GE(all[j], -1.5);
      ASSERT_LE(all[j], 1.5);
    }
  }
  // the search space is the free axes only, and they do not vary on the fixed ones
  EXPECT_EQ(r.free_dims, 48);
  for (int i : {2, 11, 29}) EXPECT_EQ(r.std[i], 0.0);
  for (int i : {0, 1, 3, 50}) EXPECT_GT(r.std[i], 0.0);
  // and it moves towards the target: the mean, from 0 (error 48 x 0.04)
  double err0 = 0, err = 0;
  for (int i = 0; i < 51; i++) {
    if (i == 2 || i == 11 || i == 29) continue;
    err0 += target[i] * target[i];
    err += (r.mean[i] - target[i]) * (r.mean[i] - target[i]);
  }
  EXPECT_LT(err, 0.8 * err0);
}

TEST(Cmaes, SamplesStillOutsideAfterTheResamplingsAreClamped) {
  // the mean on the upper face of all 48 free axes: a sample is inside with
  // probability 2^-48, so the resamplings run out and the sample is clamped;
  // none is ever handed out outside the box
  std::vector<double> target(51, 3.0);
  std::vector<double> all;
  const Outcome r = optimise(target, 1.5, 3, &all);
  EXPECT_EQ(r.clamped, 3 * 6);
  for (double v : all) {
    ASSERT_GE(v, -1.5);
    ASSERT_LE(v, 1.5);
  }
}

}  // namespace
