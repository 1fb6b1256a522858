#include "cmaes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "rng.h"

namespace mocon {
namespace {

// Cyclic Jacobi eigen-decomposition of a symmetric n x n matrix (row-major):
// a is destroyed, eigenvalues to d, eigenvectors to the columns of v.
void jacobi_eigen(int n, double* a, double* d, double* v) {
  for (int i = 0; i < n * n; i++) v[i] = 0;
  for (int i = 0; i < n; i++) v[i * n + i] = 1;
  for (int sweep = 0; sweep < 60; sweep++) {
    double off = 0;
    for (int p = 0; p < n; p++) {
      for (int q = p + 1; q < n; q++) off += a[p * n + q] * a[p * n + q];
    }
    if (off < 1e-30) break;
    for (int p = 0; p < n; p++) {
      for (int q = p + 1; q < n; q++) {
        const double apq = a[p * n + q];
        if (std::fabs(apq) < 1e-300) continue;
        const double theta = (a[q * n + q] - a[p * n + p]) / (2 * apq);
        const double t = (theta >= 0 ? 1 : -1) / (std::fabs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < n; k++) {  // columns p, q
          const double akp = a[k * n + p], akq = a[k * n + q];
          a[k * n + p] = c * akp - s * akq;
          a[k * n + q] = s * akp + c * akq;
        }
        for (int k = 0; k < n; k++) {  // rows p, q
          const double apk = a[p * n + k], aqk = a[q * n + k];
          a[p * n + k] = c * apk - s * aqk;
          a[q * n + k] = s * apk + c * aqk;
        }
        for (int k = 0; k < n; k++) {
          const double vkp = v[k * n + p], vkq = v[k * n + q];
          v[k * n + p] = c * vkp - s * vkq;
          v[k * n + q] = s * vkp + c * vkq;
        }
      }
    }
  }
  for (int i = 0; i < n; i++) d[i] = a[i * n + i];
}

}  // namespace

Cmaes::Cmaes(const CmaesOptions& opt, const double* x0, double sigma0, const double* lower, const double* upper)
    : dim_(opt.dim), max_resamples_(opt.max_resamples), seed_(opt.seed), sigma_(sigma0) {
  bounded_ = lower && upper;
  full_mean_.assign(x0, x0 + dim_);
  for (int i = 0; i < dim_; i++) {
    if (!bounded_ || upper[i] > lower[i]) {
      free_.push_back(i);
    } else {
      full_mean_[i] = lower[i];  // pinned
    }
  }
  n_ = (int)free_.size();
  const double n = std::max(n_, 1);
  lambda_ = opt.population > 0 ? opt.population : 4 + (int)std::floor(3 * std::log(n));
  mu_ = lambda_ / 2;
  w_.resize(mu_);
  for (int i = 0; i < mu_; i++) w_[i] = std::log((lambda_ + 1) / 2.0) - std::log(i + 1.0);
  const double sw = std::accumulate(w_.begin(), w_.end(), 0.0);
  double sw2 = 0;
  for (double& w : w_) {
    w /= sw;
    sw2 += w * w;
  }
  mueff_ = 1 / sw2;
  cs_ = (mueff_ + 2) / (n + mueff_ + 5);
  ds_ = 1 + 2 * std::max(0.0, std::sqrt((mueff_ - 1) / (n + 1)) - 1) + cs_;
  cc_ = (4 + mueff_ / n) / (n + 4 + 2 * mueff_ / n);
  c1_ = 2 / ((n + 1.3) * (n + 1.3) + mueff_);
  cmu_ = std::min(1 - c1_, 2 * (mueff_ - 2 + 1 / mueff_) / ((n + 2) * (n + 2) + mueff_));
  chi_n_ = std::sqrt(n) * (1 - 1 / (4 * n) + 1 / (21 * n * n));

  m_.resize(n_);
  for (int i = 0; i < n_; i++) m_[i] = x0[free_[i]];
  ps_.assign(n_, 0.0);
  pc_.assign(n_, 0.0);
  C_.assign((size_t)n_ * n_, 0.0);
  B_.assign((size_t)n_ * n_, 0.0);
  D_.assign(n_, 1.0);
  for (int i = 0; i < n_; i++) C_[i * n_ + i] = B_[i * n_ + i] = 1;
  if (bounded_) {
    lo_.resize(n_);
    hi_.resize(n_);
    for (int i = 0; i < n_; i++) {
      lo_[i] = lower[free_[i]];
      hi_[i] = upper[free_[i]];
    }
  }
  z_.assign((size_t)lambda_ * n_, 0.0);
  y_.assign((size_t)lambda_ * n_, 0.0);
  x_.assign((size_t)lambda_ * n_, 0.0);
  order_.resize(lambda_);
  yw_.assign(n_, 0.0);
  tmp_.assign((size_t)n_ * n_, 0.0);
  old_m_.assign(n_, 0.0);
  best_x_ = full_mean_;
  best_f_ = std::numeric_limits<double>::infinity();
}

void Cmaes::Ask(double* xs) {
  for (int k = 0; k < lambda_; k++) {
    double* z = z_.data() + (size_t)k * n_;
    double* y = y_.data() + (size_t)k * n_;
    double* x = x_.data() + (size_t)k * n_;
    for (int attempt = 0;; attempt++) {
      for (int i = 0; i < n_; i++) {
        z[i] = counter_normal(seed_, (uint64_t)gen_, (uint64_t)k, (uint64_t)(attempt * n_ + i));
      }
      for (int i = 0; i < n_; i++) {  // y = B D z
        double s = 0;
        for (int j = 0; j < n_; j++) s += B_[i * n_ + j] * D_[j] * z[j];
        y[i] = s;
      }
      bool inside = true;
      for (int i = 0; i < n_; i++) {
        x[i] = m_[i] + sigma_ * y[i];
        if (bounded_ && (x[i] < lo_[i] || x[i] > hi_[i])) inside = false;
      }
      if (inside) break;
      if (attempt >= max_resamples_) {
        // still outside after the allowed resamplings: clamp, and let the
        // update see the step that was actually taken
        for (int i = 0; i < n_; i++) {
          x[i] = std::min(std::max(x[i], lo_[i]), hi_[i]);
          y[i] = (x[i] - m_[i]) / sigma_;
        }
        clamped_++;
        break;
      }
    }
    double* out = xs + (size_t)k * dim_;
    std::copy(full_mean_.begin(), full_mean_.end(), out);  // fixed axes at their value
    for (int i = 0; i < n_; i++) out[free_[i]] = x[i];
  }
}

void Cmaes::Tell(const double* fitness) {
  evals_ += lambda_;
  std::iota(order_.begin(), order_.end(), 0);
  std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) { return fitness[a] < fitness[b]; });
  if (fitness[order_[0]] < best_f_) {
    best_f_ = fitness[order_[0]];
    for (int i = 0; i < n_; i++) best_x_[free_[i]] = x_[(size_t)order_[0] * n_ + i];
  }
  if (n_ == 0) {  // every axis fixed: nothing to adapt
    gen_++;
    return;
  }
  // weighted mean step y_w, new mean
  std::fill(yw_.begin(), yw_.end(), 0.0);
  for (int r = 0; r < mu_; r++) {
    const double* y = y_.data() + (size_t)order_[r] * n_;
    for (int i = 0; i < n_; i++) yw_[i] += w_[r] * y[i];
  }
  old_m_ = m_;
  for (int i = 0; i < n_; i++) {
    m_[i] += sigma_ * yw_[i];
    full_mean_[free_[i]] = m_[i];
  }

  // step-size path: C^-1/2 y_w = B D^-1 B^T y_w
  double* t = tmp_.data();
  for (int j = 0; j < n_; j++) {
    double s = 0;
    for (int i = 0; i < n_; i++) s += B_[i * n_ + j] * yw_[i];
    t[j] = s / D_[j];
  }
  const double a = std::sqrt(cs_ * (2 - cs_) * mueff_);
  double ps_norm2 = 0;
  for (int i = 0; i < n_; i++) {
    double s = 0;
    for (int j = 0; j < n_; j++) s += B_[i * n_ + j] * t[j];
    ps_[i] = (1 - cs_) * ps_[i] + a * s;
    ps_norm2 += ps_[i] * ps_[i];
  }
  const double ps_norm = std::sqrt(ps_norm2);
  const bool hsig =
      ps_norm / std::sqrt(1 - std::pow(1 - cs_, 2.0 * (gen_ + 1))) < (1.4 + 2.0 / (n_ + 1)) * chi_n_;

  // covariance path and matrix
  const double b = std::sqrt(cc_ * (2 - cc_) * mueff_);
  for (int i = 0; i < n_; i++) pc_[i] = (1 - cc_) * pc_[i] + (hsig ? b * yw_[i] : 0);
  const double keep = 1 - c1_ - cmu_ + (hsig ? 0 : c1_ * cc_ * (2 - cc_));
  for (int i = 0; i < n_; i++) {
    for (int j = 0; j <= i; j++) {
      double rank_mu = 0;
      for (int r = 0; r < mu_; r++) {
        const double* y = y_.data() + (size_t)order_[r] * n_;
        rank_mu += w_[r] * y[i] * y[j];
      }
      const double c = keep * C_[i * n_ + j] + c1_ * pc_[i] * pc_[j] + cmu_ * rank_mu;
      C_[i * n_ + j] = C_[j * n_ + i] = c;
    }
  }
  sigma_ *= std::exp((cs_ / ds_) * (ps_norm / chi_n_ - 1));
  gen_++;
  UpdateEigen();
}

void Cmaes::UpdateEigen() {
  std::copy(C_.begin(), C_.end(), tmp_.begin());
  jacobi_eigen(n_, tmp_.data(), D_.data(), B_.data());
  for (int i = 0; i < n_; i++) D_[i] = std::sqrt(std::max(D_[i], 1e-300));
}

void Cmaes::StdDev(double* out) const {
  std::fill(out, out + dim_, 0.0);  // fixed axes do not vary
  for (int i = 0; i < n_; i++) out[free_[i]] = sigma_ * std::sqrt(C_[i * n_ + i]);
}

}  // namespace mocon
