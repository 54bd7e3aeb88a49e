// lossSat, exponential, linear and combined rewards: reverse pass (mean, variance, C) against
// finite differences; Monte Carlo of the exponential reward.
#include "safepilco/core/state_cost.h"

#include <gtest/gtest.h>

#include "fd_check.h"

namespace safepilco::core::testing {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

void check_cost(const StateCost& cost, envs::Rng& rng) {
  const Eigen::Index D = cost.state_dim();
  const Point x{random_matrix(D, 1, rng, 0.5), random_spd(D, rng, 0.4), VectorXd()};
  const Forward f = [&](const Point& p) {
    const CostMoments c = cost.moments(p.m, p.s);
    return std::vector<MatrixXd>{MatrixXd::Constant(1, 1, c.mean), MatrixXd::Constant(1, 1, c.variance), c.C};
  };
  const Backward b = [&](const Point& p, const std::vector<MatrixXd>& w) {
    BlockGradient g{VectorXd::Zero(D), MatrixXd::Zero(D, D), VectorXd()};
    cost.backward(p.m, p.s, w[0](0), w[1](0), w[2], g.dm, g.ds);
    return g;
  };
  expect_reverse_matches_fd(x, f, b, kMean | kCov);
}

MatrixXd singular_weights() { return VectorXd((VectorXd(4) << 1.0, 0.0, 2.0, 0.5).finished()).asDiagonal(); }

TEST(StateCosts, SaturatingCostSingularWeights) {
  envs::Rng rng(41);
  check_cost(SaturatingCost(singular_weights(), random_matrix(4, 1, rng)), rng);
}

TEST(StateCosts, ExponentialRewardFullWeights) {
  envs::Rng rng(42);
  check_cost(ExponentialReward(random_spd(3, rng, 1.0), random_matrix(3, 1, rng), false), rng);
}

TEST(StateCosts, LinearReward) {
  envs::Rng rng(43);
  check_cost(LinearReward(random_matrix(3, 1, rng)), rng);
}

TEST(StateCosts, CombinedReward) {
  envs::Rng rng(44);
  std::vector<std::unique_ptr<StateCost>> parts;
  parts.push_back(std::make_unique<ExponentialReward>(random_spd(3, rng, 1.0), random_matrix(3, 1, rng)));
  parts.push_back(std::make_unique<LinearReward>(random_matrix(3, 1, rng)));
  const CombinedReward c(std::move(parts), {0.7, -0.2});
  check_cost(c, rng);
  const CombinedReward copy(c);
  const VectorXd m = random_matrix(3, 1, rng);
  const MatrixXd s = random_spd(3, rng);
  EXPECT_EQ(copy.moments(m, s).mean, c.moments(m, s).mean);
}

TEST(StateCosts, ExponentialRewardMatchesMonteCarlo) {
  envs::Rng rng(45);
  const MatrixXd W = random_spd(3, rng, 1.0);
  const VectorXd z = random_matrix(3, 1, rng, 0.3), m = random_matrix(3, 1, rng, 0.3);
  const MatrixXd s = random_spd(3, rng, 0.5);
  const CostMoments r = ExponentialReward(W, z, false).moments(m, s);
  const Eigen::LLT<MatrixXd> llt(s);
  double sum = 0, sum2 = 0;
  VectorXd cross = VectorXd::Zero(3);
  const int N = 200000;
  for (int k = 0; k < N; ++k) {
    VectorXd e(3);
    for (int i = 0; i < 3; ++i) e(i) = rng.normal();
    const VectorXd x = m + llt.matrixL() * e;
    const double v = std::exp(-0.5 * (x - z).dot(W * (x - z)));
    sum += v;
    sum2 += v * v;
    cross += (x - m) * v;
  }
  EXPECT_NEAR(r.mean, sum / N, 3e-3);
  EXPECT_NEAR(r.variance, sum2 / N - (sum / N) * (sum / N), 3e-3);
  EXPECT_LT((s.ldlt().solve(cross / N) - r.C).cwiseAbs().maxCoeff(), 2e-2);
}

TEST(StateCosts, SaturatingIsOneMinusReward) {
  envs::Rng rng(46);
  const MatrixXd W = random_spd(2, rng, 1.0);
  const VectorXd z = random_matrix(2, 1, rng), m = random_matrix(2, 1, rng);
  const MatrixXd s = random_spd(2, rng);
  const CostMoments c = SaturatingCost(W, z).moments(m, s);
  const CostMoments r = ExponentialReward(W, z).moments(m, s);
  EXPECT_DOUBLE_EQ(c.mean, 1.0 - r.mean);
  EXPECT_EQ(c.variance, r.variance);
  EXPECT_TRUE(c.C.isApprox(-r.C));
}

TEST(StateCosts, VarianceClampOnlyWhenAsked) {
  const MatrixXd W = MatrixXd::Identity(2, 2);
  const VectorXd far = VectorXd::Constant(2, 30.0);
  const MatrixXd s = 1e-4 * MatrixXd::Identity(2, 2);
  EXPECT_EQ(ExponentialReward(W, VectorXd::Zero(2), true).moments(far, s).variance, 0.0);
  EXPECT_THROW(ExponentialReward(MatrixXd::Identity(2, 2), VectorXd::Zero(3)), std::invalid_argument);
}

}  // namespace
}  // namespace safepilco::core::testing
