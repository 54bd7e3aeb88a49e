// Small seeded synthetic data sets for the GP tests.
#ifndef SAFEPILCO_TESTS_GP_TEST_DATA_H_
#define SAFEPILCO_TESTS_GP_TEST_DATA_H_

#include <Eigen/Dense>
#include <cmath>

#include "safepilco/envs/random.h"

namespace safepilco::gp::testing {

// Uniform entries in [lo, hi) from a fixed stream.
inline Eigen::MatrixXd uniform_matrix(Eigen::Index rows, Eigen::Index cols, unsigned seed, double lo = 0.0,
                                      double hi = 1.0) {
  envs::Rng rng(seed);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m(i) = rng.uniform(lo, hi);
  return m;
}

// Smooth targets (one column per output) of inputs X plus small seeded noise.
inline Eigen::MatrixXd smooth_targets(const Eigen::MatrixXd& X, Eigen::Index outputs, unsigned seed,
                                      double noise = 1e-2) {
  const Eigen::MatrixXd A = uniform_matrix(X.cols(), outputs, seed, -1.0, 1.0);
  const Eigen::MatrixXd e = uniform_matrix(X.rows(), outputs, seed + 1, -noise, noise);
  return (X * A).array().sin().matrix() + 0.3 * (X * A).array().square().matrix() + e;
}

// Central finite differences of a scalar function at x (step h per coordinate).
template <typename F>
Eigen::VectorXd central_difference(const F& f, const Eigen::VectorXd& x, double h = 1e-6) {
  Eigen::VectorXd g(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    g(i) = (f(xp) - f(xm)) / (2.0 * h);
  }
  return g;
}

// max |a - b| / max(max |b|, 1): a gradient comparison robust to near-zero components.
inline double gradient_error(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(b.cwiseAbs().maxCoeff(), 1.0);
}

}  // namespace safepilco::gp::testing

#endif  // SAFEPILCO_TESTS_GP_TEST_DATA_H_
