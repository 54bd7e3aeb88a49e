// gp0 / gp2 moment matching: reverse pass against central finite differences, with respect to
// the input mean and covariance and (gp2) the model: training inputs, targets, hyperparameters.
#include "safepilco/core/moment_matching.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "problems.h"
#include "safepilco/core/gp_factorisation.h"

namespace safepilco::core::testing {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

std::vector<MatrixXd> as_outputs(const GpMoments& g) { return {g.M, g.S, g.V}; }

class GpMomentsFd : public ::testing::TestWithParam<GpMomentKind> {};

TEST_P(GpMomentsFd, InputMeanAndCovariance) {
  envs::Rng rng(11);
  const GpData data = random_gp_data(25, 3, 3, rng);
  const GpPosterior gp = full_gp_posterior(data.inputs, data.targets, data.hyp);
  const GpMomentMatcher mm(gp, GetParam());
  const Point x{random_matrix(3, 1, rng, 0.5), random_spd(3, rng, 0.3), VectorXd()};
  const Forward f = [&](const Point& p) { return as_outputs(mm.forward(p.m, p.s, nullptr)); };
  const Backward b = [&](const Point& p, const std::vector<MatrixXd>& w) {
    GpMomentTape tape;
    mm.forward(p.m, p.s, &tape);
    BlockGradient g{VectorXd::Zero(3), MatrixXd::Zero(3, 3), VectorXd()};
    mm.backward(tape, w[0], w[1], w[2], g.dm, g.ds, nullptr);
    return g;
  };
  expect_reverse_matches_fd(x, f, b, kMean | kCov);
}

INSTANTIATE_TEST_SUITE_P(Kinds, GpMomentsFd, ::testing::Values(GpMomentKind::kFull, GpMomentKind::kMeanOnly));

// gp2d: derivatives with respect to training inputs, targets and hyperparameters (all rows,
// through beta = (K + sn^2 I)^-1 y as well as directly).
TEST(GpMoments, Gp2ModelInputsTargetsHyperparameters) {
  envs::Rng rng(12);
  const Index n = 12, D = 2, E = 2;
  const GpData data = random_gp_data(n, D, E, rng);
  const auto unpack = [&](const VectorXd& p) {
    return full_gp_posterior(p.head(n * D).reshaped(n, D), p.segment(n * D, n * E).reshaped(n, E),
                             p.tail((D + 2) * E).reshaped(D + 2, E));
  };
  VectorXd p0(n * D + n * E + (D + 2) * E);
  p0 << data.inputs.reshaped(), data.targets.reshaped(), data.hyp.reshaped();
  const Point x{random_matrix(D, 1, rng, 0.5), random_spd(D, rng, 0.3), p0};
  const Forward f = [&](const Point& p) {
    const GpPosterior gp = unpack(p.p);
    return as_outputs(GpMomentMatcher(gp, GpMomentKind::kMeanOnly).forward(p.m, p.s, nullptr));
  };
  const Backward b = [&](const Point& p, const std::vector<MatrixXd>& w) {
    const GpPosterior gp = unpack(p.p);
    const GpMomentMatcher mm(gp, GpMomentKind::kMeanOnly);
    GpMomentTape tape;
    mm.forward(p.m, p.s, &tape);
    BlockGradient g{VectorXd::Zero(D), MatrixXd::Zero(D, D), VectorXd()};
    GpModelAdjoint model;
    mm.backward(tape, w[0], w[1], w[2], g.dm, g.ds, &model);
    MatrixXd dt = MatrixXd::Zero(n, E);
    full_gp_beta_backward(gp, model.beta, model.inputs, dt, model.hyp);
    g.dp.resize(p.p.size());
    g.dp << model.inputs.reshaped(), dt.reshaped(), model.hyp.reshaped();
    return g;
  };
  expect_reverse_matches_fd(x, f, b, kAll);
}

TEST(GpMoments, PointInputIsTheGpPosterior) {
  envs::Rng rng(13);
  const GpData data = random_gp_data(20, 3, 2, rng);
  const GpPosterior gp = full_gp_posterior(data.inputs, data.targets, data.hyp);
  const VectorXd x = random_matrix(3, 1, rng, 0.5);
  const GpMoments g = GpMomentMatcher(gp, GpMomentKind::kFull).forward(x, MatrixXd::Zero(3, 3), nullptr);
  for (Index a = 0; a < 2; ++a) {
    MatrixXd X1(gp.size() + 1, 3);
    X1 << gp.inputs, x.transpose();
    const MatrixXd K = se_kernel(X1, data.hyp.col(a));
    const VectorXd k = K.col(gp.size()).head(gp.size());
    EXPECT_NEAR(g.M(a), k.dot(gp.beta.col(a)), 1e-12);
    EXPECT_NEAR(g.S(a, a), K(gp.size(), gp.size()) - k.dot(gp.iK[static_cast<size_t>(a)] * k), 1e-12);
  }
}

TEST(GpMoments, TargetOffsetShiftsTheMeanOnly) {
  envs::Rng rng(14);
  const GpData data = random_gp_data(15, 2, 2, rng);
  GpPosterior gp = full_gp_posterior(data.inputs, data.targets, data.hyp);
  const VectorXd m = random_matrix(2, 1, rng, 0.3);
  const MatrixXd s = random_spd(2, rng);
  const GpMoments g0 = GpMomentMatcher(gp, GpMomentKind::kFull).forward(m, s, nullptr);
  gp.target_offset = VectorXd::Constant(2, 3.0);
  const GpMoments g1 = GpMomentMatcher(gp, GpMomentKind::kFull).forward(m, s, nullptr);
  EXPECT_TRUE(g1.M.isApprox(g0.M + gp.target_offset, 1e-15));
  EXPECT_EQ(g1.S, g0.S);
  EXPECT_EQ(g1.V, g0.V);
}

TEST(GpMoments, RejectsInconsistentInput) {
  envs::Rng rng(15);
  const GpData data = random_gp_data(10, 2, 2, rng);
  GpPosterior gp = full_gp_posterior(data.inputs, data.targets, data.hyp);
  const GpMomentMatcher mm(gp, GpMomentKind::kFull);
  EXPECT_THROW(mm.forward(VectorXd::Zero(3), MatrixXd::Zero(3, 3), nullptr), std::invalid_argument);
  EXPECT_THROW(mm.forward(VectorXd::Zero(2), -MatrixXd::Identity(2, 2) * 1e3, nullptr), std::runtime_error);
  gp.iK.clear();
  EXPECT_THROW(GpMomentMatcher(gp, GpMomentKind::kFull), std::invalid_argument);
  EXPECT_NO_THROW(GpMomentMatcher(gp, GpMomentKind::kMeanOnly));
}

// s = -0.7 Lambda (same lengthscales for every output) passes the per-output Cholesky check
// (B = 0.3 I) but gives every pair det(R) = (1 - 1.4)^3 < 0: the failure is raised inside the
// pair loop, on the serial path (n = 10) and on the OpenMP path (n = 100), and must arrive here
// as the pair's std::runtime_error, not as std::terminate.
TEST(GpMoments, PairFailureIsRethrownOnSerialAndThreadedPaths) {
  for (const Index n : {Index{10}, Index{100}}) {
    envs::Rng rng(16);
    GpData data = random_gp_data(n, 3, 3, rng);
    const VectorXd log_ell = VectorXd::Constant(3, std::log(1.2));
    for (Index a = 0; a < 3; ++a) data.hyp.col(a).head(3) = log_ell;
    const GpPosterior gp = full_gp_posterior(data.inputs, data.targets, data.hyp);
    const MatrixXd s = -0.7 * (2.0 * log_ell).array().exp().matrix().asDiagonal().toDenseMatrix();
    for (const GpMomentKind kind : {GpMomentKind::kFull, GpMomentKind::kMeanOnly}) {
      const GpMomentMatcher mm(gp, kind);
      GpMomentTape tape;
      try {
        mm.forward(VectorXd::Zero(3), s, &tape);
        ADD_FAILURE() << "n = " << n << ": no exception";
      } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("det(R) <= 0"), std::string::npos) << "n = " << n << ": " << e.what();
      }
    }
  }
}

}  // namespace
}  // namespace safepilco::core::testing
