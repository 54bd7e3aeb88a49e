// The GP primitives core owns for the whole trainer: the SE-ARD kernel matrix, the shifted
// Cholesky factorisation, its log-determinant, solve and inverse, and the full-GP posterior built
// from them.
#include "safepilco/core/gp_factorisation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "safepilco/envs/random.h"

namespace safepilco::core {
namespace {

Eigen::MatrixXd uniform_matrix(Eigen::Index rows, Eigen::Index cols, std::uint64_t seed) {
  envs::Rng rng(seed);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m(i) = rng.uniform(-1.0, 1.0);
  return m;
}

TEST(GpFactorisation, KernelIsTheSeArdFormula) {
  const Eigen::MatrixXd x = uniform_matrix(7, 3, 1);
  Eigen::VectorXd hyp(5);
  hyp << std::log(0.7), std::log(1.3), std::log(2.0), std::log(1.5), std::log(0.1);
  const Eigen::MatrixXd K = se_kernel(x, hyp);
  for (Eigen::Index i = 0; i < 7; ++i) {
    for (Eigen::Index j = 0; j < 7; ++j) {
      double q = 0.0;
      for (Eigen::Index d = 0; d < 3; ++d) q += std::pow((x(i, d) - x(j, d)) / std::exp(hyp(d)), 2);
      EXPECT_NEAR(K(i, j), 2.25 * std::exp(-0.5 * q), 1e-14) << i << "," << j;
    }
  }
  // The two-argument form on scaled inputs is the same arithmetic.
  const Eigen::MatrixXd xs = scale_inputs(x, hyp.head(3));
  EXPECT_EQ(se_kernel(xs, xs, std::exp(2.0 * hyp(3))), K);
  EXPECT_THROW(se_kernel(xs, xs.leftCols(2), 1.0), std::invalid_argument);
}

TEST(GpFactorisation, InverseFromCholeskyMatchesTheDirectInverse) {
  for (const Eigen::Index n : {5, 64, 65, 300}) {
    const Eigen::MatrixXd R = uniform_matrix(n, n, 3);
    const Eigen::MatrixXd A = R * R.transpose() + Eigen::MatrixXd::Identity(n, n);
    Eigen::MatrixXd factor;
    ASSERT_TRUE(shifted_cholesky(A, 0.0, factor));
    const Eigen::MatrixXd direct = A.llt().solve(Eigen::MatrixXd::Identity(n, n));
    const Eigen::VectorXd y = uniform_matrix(n, 1, 4);
    EXPECT_LT((solve_with_factor(factor, y) - direct * y).cwiseAbs().maxCoeff(), 1e-10 * (direct * y).norm()) << n;
    EXPECT_NEAR(log_det_from_factor(factor), std::log(A.determinant()), 1e-9 * std::abs(std::log(A.determinant())))
        << n;
    Eigen::MatrixXd inv;
    inverse_from_factor(factor, inv);
    EXPECT_LT((inv - direct).cwiseAbs().maxCoeff(), 1e-10 * direct.cwiseAbs().maxCoeff()) << n;
    EXPECT_EQ(inv, inv.transpose()) << n;
  }
}

TEST(GpFactorisation, NlmlGradientSumsAreTheirDefinition) {
  for (const Eigen::Index n : {5, 65, 300}) {
    const Eigen::MatrixXd xs = uniform_matrix(n, 3, 5);
    const Eigen::MatrixXd K = se_kernel(xs, xs, 1.5);
    Eigen::MatrixXd factor, w, sums;
    ASSERT_TRUE(shifted_cholesky(K, 0.1, factor));
    const Eigen::VectorXd alpha = solve_with_factor(factor, uniform_matrix(n, 1, 6));
    const Eigen::MatrixXd W = (K + 0.1 * Eigen::MatrixXd::Identity(n, n)).inverse() - alpha * alpha.transpose();
    const double trace_w = nlml_gradient_sums(factor, K, alpha, xs, w, sums);
    const Eigen::MatrixXd G = W.cwiseProduct(K);
    Eigen::MatrixXd want(n, 4);
    want << G * xs, G.rowwise().sum();
    EXPECT_NEAR(trace_w, W.trace(), 1e-10 * std::abs(W.trace())) << n;
    EXPECT_LT((sums - want).cwiseAbs().maxCoeff(), 1e-9 * want.cwiseAbs().maxCoeff()) << n;
  }
}

TEST(GpFactorisation, ShiftedCholeskyRefusesWhatIsNotPositiveDefinite) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Ones(3, 3);  // rank 1
  Eigen::MatrixXd factor;
  EXPECT_FALSE(shifted_cholesky(A, 0.0, factor));
  EXPECT_TRUE(shifted_cholesky(A, 1e-6, factor));
  EXPECT_NEAR(
      (factor.triangularView<Eigen::Lower>() * factor.triangularView<Eigen::Lower>().transpose().toDenseMatrix() - A -
       1e-6 * Eigen::MatrixXd::Identity(3, 3))
          .cwiseAbs()
          .maxCoeff(),
      0.0, 1e-14);
  EXPECT_FALSE(shifted_cholesky(A, std::numeric_limits<double>::quiet_NaN(), factor));
  EXPECT_FALSE(shifted_cholesky(Eigen::MatrixXd::Identity(3, 2), 1.0, factor)) << "not square";
  A(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(shifted_cholesky(A, 1.0, factor));
}

TEST(GpFactorisation, PosteriorIsBuiltFromThePrimitives) {
  const Eigen::MatrixXd x = uniform_matrix(20, 2, 5);
  const Eigen::MatrixXd y = uniform_matrix(20, 2, 6);
  Eigen::MatrixXd hyp(4, 2);
  hyp << -0.3, 0.2, 0.1, -0.4, 0.0, 0.3, -2.0, -1.5;
  const GpPosterior gp = full_gp_posterior(x, y, hyp);
  for (Eigen::Index a = 0; a < 2; ++a) {
    Eigen::MatrixXd L;
    ASSERT_TRUE(shifted_cholesky(se_kernel(x, hyp.col(a)), std::exp(2.0 * hyp(3, a)), L));
    EXPECT_EQ(gp.beta.col(a), solve_with_factor(L, y.col(a))) << a;
    Eigen::MatrixXd iK;
    inverse_from_factor(L, iK);
    EXPECT_EQ(gp.iK[static_cast<std::size_t>(a)], iK) << a;
  }
  Eigen::MatrixXd dup(3, 2);
  dup << 0.1, 0.2, 0.1, 0.2, 0.3, 0.4;  // a repeated input and no noise: K is singular
  Eigen::MatrixXd hyp0 = Eigen::MatrixXd::Zero(4, 1);
  hyp0(3, 0) = -std::numeric_limits<double>::infinity();
  EXPECT_THROW(full_gp_posterior(dup, Eigen::MatrixXd::Ones(3, 1), hyp0), std::runtime_error);
}

}  // namespace
}  // namespace safepilco::core
