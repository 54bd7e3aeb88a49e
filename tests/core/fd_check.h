// Finite-difference checks of reverse passes: for a block x = (m, s, p) -> outputs, the
// adjoint-weighted directional derivative <w, (f(x + h d) - f(x - h d)) / 2h> must match
// <grad(w), d> for random directions d (covariance directions symmetric).
#ifndef SAFEPILCO_TESTS_CORE_FD_CHECK_H_
#define SAFEPILCO_TESTS_CORE_FD_CHECK_H_

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <functional>
#include <vector>

#include "safepilco/core/jacobian.h"
#include "safepilco/envs/random.h"

namespace safepilco::core::testing {

struct Point {
  Eigen::VectorXd m;
  Eigen::MatrixXd s;
  Eigen::VectorXd p;
};

using Forward = std::function<std::vector<Eigen::MatrixXd>(const Point&)>;
using Backward = std::function<BlockGradient(const Point&, const std::vector<Eigen::MatrixXd>& adjoints)>;

inline Eigen::MatrixXd random_matrix(Eigen::Index r, Eigen::Index c, envs::Rng& rng, double scale = 1.0) {
  Eigen::MatrixXd m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m(i) = scale * rng.normal();
  return m;
}

inline Eigen::MatrixXd random_spd(Eigen::Index d, envs::Rng& rng, double scale = 0.1) {
  const Eigen::MatrixXd a = random_matrix(d, d, rng);
  return scale * (a * a.transpose() / static_cast<double>(d) + 0.2 * Eigen::MatrixXd::Identity(d, d));
}

inline double weighted(const std::vector<Eigen::MatrixXd>& w, const std::vector<Eigen::MatrixXd>& y) {
  double s = 0.0;
  for (size_t k = 0; k < w.size(); ++k) s += w[k].cwiseProduct(y[k]).sum();
  return s;
}

// Which parts of x the random directions move.
enum Parts { kMean = 1, kCov = 2, kParams = 4, kAll = 7 };

inline void expect_reverse_matches_fd(const Point& x, const Forward& f, const Backward& b, int parts, double h = 1e-3,
                                      double tol = 1e-6, unsigned seed = 7, int directions = 3) {
  envs::Rng rng(seed);
  const std::vector<Eigen::MatrixXd> y0 = f(x);
  std::vector<Eigen::MatrixXd> w;
  for (const auto& y : y0) w.push_back(random_matrix(y.rows(), y.cols(), rng));
  const BlockGradient g = b(x, w);
  ASSERT_EQ(g.dm.size(), x.m.size());
  ASSERT_EQ(g.ds.rows(), x.s.rows());
  ASSERT_EQ(g.dp.size(), x.p.size());
  for (int part : {kMean, kCov, kParams}) {
    if (!(parts & part)) continue;
    if (part == kParams && x.p.size() == 0) continue;
    for (int k = 0; k < directions; ++k) {
      Point d{Eigen::VectorXd::Zero(x.m.size()), Eigen::MatrixXd::Zero(x.s.rows(), x.s.cols()),
              Eigen::VectorXd::Zero(x.p.size())};
      if (part == kMean) d.m = random_matrix(x.m.size(), 1, rng);
      if (part == kCov) {
        const Eigen::MatrixXd a = random_matrix(x.s.rows(), x.s.cols(), rng, 0.1);
        d.s = a + a.transpose();
      }
      if (part == kParams) d.p = random_matrix(x.p.size(), 1, rng);
      const auto central = [&](double step) {
        Point xp = x, xm = x;
        xp.m += step * d.m;
        xm.m -= step * d.m;
        xp.s += step * d.s;
        xm.s -= step * d.s;
        xp.p += step * d.p;
        xm.p -= step * d.p;
        return (weighted(w, f(xp)) - weighted(w, f(xm))) / (2.0 * step);
      };
      // Richardson extrapolation of two central differences: O(h^4) truncation error, so a
      // step large enough to keep round-off small.
      const double fd = (4.0 * central(0.5 * h) - central(h)) / 3.0;
      const double an = g.dm.dot(d.m) + g.ds.cwiseProduct(d.s).sum() + g.dp.dot(d.p);
      const double scale = std::max({std::abs(fd), std::abs(an), 1e-8});
      EXPECT_LE(std::abs(fd - an) / scale, tol)
          << "part " << part << " direction " << k << ": finite difference " << fd << ", reverse " << an;
    }
  }
}

}  // namespace safepilco::core::testing

#endif  // SAFEPILCO_TESTS_CORE_FD_CHECK_H_
