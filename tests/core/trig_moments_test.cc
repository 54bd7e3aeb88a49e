// gSin / gTrig: reverse pass against finite differences, and Monte Carlo of the moments.
#include "safepilco/core/trig_moments.h"

#include <gtest/gtest.h>

#include "fd_check.h"

namespace safepilco::core::testing {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

void check_terms(const std::vector<TrigTerm>& terms, unsigned seed) {
  envs::Rng rng(seed);
  const Point x{random_matrix(4, 1, rng), random_spd(4, rng, 0.5), VectorXd()};
  const Forward f = [&](const Point& p) {
    const TrigMoments t = trig_moments(p.m, p.s, terms);
    return std::vector<MatrixXd>{t.M, t.S, t.C};
  };
  const Backward b = [&](const Point& p, const std::vector<MatrixXd>& w) {
    BlockGradient g{VectorXd::Zero(4), MatrixXd::Zero(4, 4), VectorXd()};
    trig_moments_backward(p.m, p.s, terms, w[0], w[1], w[2], g.dm, g.ds);
    return g;
  };
  expect_reverse_matches_fd(x, f, b, kMean | kCov);
}

TEST(TrigMoments, GSinReverseMatchesFiniteDifferences) {
  check_terms(gsin_terms({0, 2}, (VectorXd(2) << 2.0, 3.0).finished()), 21);
}

TEST(TrigMoments, GTrigReverseMatchesFiniteDifferences) {
  check_terms(gtrig_terms({1, 3}, (VectorXd(2) << 1.5, 0.7).finished()), 22);
}

TEST(TrigMoments, GTrigSameAngleTwiceMatchesFiniteDifferences) {
  check_terms(gtrig_terms({2, 2}, (VectorXd(2) << 1.0, 2.0).finished()), 23);
}

TEST(TrigMoments, MatchesMonteCarlo) {
  envs::Rng rng(24);
  const VectorXd m = random_matrix(3, 1, rng);
  const MatrixXd s = random_spd(3, rng, 0.8);
  const auto terms = gtrig_terms({0, 2}, (VectorXd(2) << 1.0, 2.0).finished());
  const TrigMoments t = trig_moments(m, s, terms);
  const Eigen::LLT<MatrixXd> llt(s);
  const int N = 200000;
  VectorXd mean = VectorXd::Zero(4);
  MatrixXd second = MatrixXd::Zero(4, 4), cross = MatrixXd::Zero(3, 4);
  for (int k = 0; k < N; ++k) {
    VectorXd z(3);
    for (int i = 0; i < 3; ++i) z(i) = rng.normal();
    const VectorXd x = m + llt.matrixL() * z;
    const VectorXd y =
        (VectorXd(4) << std::sin(x(0)), std::cos(x(0)), 2 * std::sin(x(2)), 2 * std::cos(x(2))).finished();
    mean += y;
    second += y * y.transpose();
    cross += (x - m) * y.transpose();
  }
  mean /= N;
  const MatrixXd cov = second / N - mean * mean.transpose();
  EXPECT_LT((mean - t.M).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_LT((cov - t.S).cwiseAbs().maxCoeff(), 0.02);
  EXPECT_LT((s.ldlt().solve(cross / N) - t.C).cwiseAbs().maxCoeff(), 0.03);
}

TEST(TrigMoments, RejectsBadIndex) {
  EXPECT_THROW(trig_moments(VectorXd::Zero(2), MatrixXd::Zero(2, 2), gsin_terms({2}, VectorXd::Ones(1))),
               std::invalid_argument);
  EXPECT_THROW(gsin_terms({0, 1}, VectorXd::Ones(1)), std::invalid_argument);
}

}  // namespace
}  // namespace safepilco::core::testing
