// CMA-ES, (mu/mu_w, lambda) with rank-one and rank-mu covariance updates and
// cumulative step-size adaptation, as in Hansen's tutorial (arXiv 1604.00772,
// reference [3] of Neural MoCon, Huang et al., CVPR 2022, supplementary),
// with that paper's Sec. 1.2 settings available: dimension 51,
// population 6, 30 generations, at most 100 resamplings of a sample that falls
// outside the box bounds (then it is clamped). Axes whose bounds have zero
// width (Table 3 fixes some, e.g. the knees' z) are not searched: the
// distribution lives on the free axes only, and the fixed ones keep their
// value. Ask/tell interface; all memory is allocated in the constructor. Random numbers are counter-based (rng.h):
// (seed, generation, sample, dimension + resampling attempt).
#ifndef MOCON_CMAES_H_
#define MOCON_CMAES_H_

#include <cstdint>
#include <vector>

namespace mocon {

struct CmaesOptions {
  int dim = 51;
  int population = 6;     // lambda; <= 0 takes the default 4 + floor(3 ln n)
  int max_resamples = 100;
  uint64_t seed = 1;
};

class Cmaes {
 public:
  // x0: initial mean; sigma0: initial step size; lower/upper may be null.
  Cmaes(const CmaesOptions& opt, const double* x0, double sigma0, const double* lower, const double* upper);

  int dim() const { return dim_; }
  // Axes searched: dim() minus those with zero-width bounds.
  int free_dims() const { return n_; }
  int population() const { return lambda_; }
  int generation() const { return gen_; }

  // Writes the next population (population() x dim()), inside the bounds.
  void Ask(double* xs);
  // Fitness of each member of the last Ask, lower is better.
  void Tell(const double* fitness);

  const double* mean() const { return full_mean_.data(); }
  double sigma() const { return sigma_; }
  // Per-coordinate standard deviation of the search distribution: sigma * sqrt(C_ii).
  void StdDev(double* out) const;
  const double* best() const { return best_x_.data(); }
  double best_fitness() const { return best_f_; }
  long evaluations() const { return evals_; }
  // Samples still outside the bounds after max_resamples, clamped (all Asks so far).
  long clamped() const { return clamped_; }

 private:
  void UpdateEigen();

  int dim_;                 // the problem's dimension
  int n_;                   // free axes: the search space's dimension
  std::vector<int> free_;   // their indices in the problem
  std::vector<double> full_mean_;  // the mean in the problem's axes (fixed ones at their value)
  int lambda_, mu_, max_resamples_;
  uint64_t seed_;
  std::vector<double> w_;
  double mueff_, cs_, ds_, cc_, c1_, cmu_, chi_n_;
  std::vector<double> m_, ps_, pc_, C_, B_, D_;   // C, B: n x n row-major; D: sqrt eigenvalues
  std::vector<double> lo_, hi_;  // bounds of the free axes
  bool bounded_ = false;
  double sigma_;
  int gen_ = 0;
  long evals_ = 0;
  long clamped_ = 0;
  std::vector<double> z_, y_, x_;   // lambda x n of the last Ask (free axes)
  std::vector<int> order_;
  std::vector<double> yw_, tmp_, old_m_;
  std::vector<double> best_x_;
  double best_f_;
};

}  // namespace mocon

#endif  // MOCON_CMAES_H_
