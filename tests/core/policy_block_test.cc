// conlin, congp and conCat(., gSin): reverse pass against finite differences with respect to the
// state mean, covariance and every policy parameter; parameter round trips and bad input.
#include <gtest/gtest.h>

#include "fd_check.h"
#include "safepilco/core/linear_policy_block.h"
#include "safepilco/core/rbf_policy_block.h"
#include "safepilco/core/squashed_policy_block.h"

namespace safepilco::core::testing {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

std::unique_ptr<PolicyBlock> make_rbf(envs::Rng& rng, Eigen::Index d, Eigen::Index U, Eigen::Index N) {
  return std::make_unique<RbfPolicyBlock>(random_matrix(N, d, rng), random_matrix(N, U, rng, 0.5),
                                          random_matrix(d, U, rng, 0.2));
}

std::unique_ptr<PolicyBlock> make_linear(envs::Rng& rng, Eigen::Index d, Eigen::Index U) {
  return std::make_unique<LinearPolicyBlock>(random_matrix(U, d, rng, 0.5), random_matrix(U, 1, rng));
}

void check_controller(const PolicyBlock& con, envs::Rng& rng) {
  const Eigen::Index d = con.input_dim();
  const Point x{random_matrix(d, 1, rng, 0.5), random_spd(d, rng, 0.3), con.params()};
  std::unique_ptr<PolicyBlock> work = con.clone();
  const Forward f = [&](const Point& p) {
    work->set_params(p.p);
    const ControlMoments u = work->moments(p.m, p.s, nullptr);
    return std::vector<MatrixXd>{u.M, u.S, u.C};
  };
  const Backward b = [&](const Point& p, const std::vector<MatrixXd>& w) {
    work->set_params(p.p);
    auto tape = work->make_tape();
    work->moments(p.m, p.s, tape.get());
    BlockGradient g{VectorXd::Zero(d), MatrixXd::Zero(d, d), VectorXd::Zero(p.p.size())};
    work->backward(*tape, ControlMoments{w[0], w[1], w[2]}, g.dm, g.ds, g.dp);
    return g;
  };
  expect_reverse_matches_fd(x, f, b, kAll);
}

TEST(Controllers, LinearReverseMatchesFiniteDifferences) {
  envs::Rng rng(31);
  check_controller(*make_linear(rng, 4, 2), rng);
}

TEST(Controllers, RbfReverseMatchesFiniteDifferences) {
  envs::Rng rng(32);
  check_controller(*make_rbf(rng, 3, 2, 8), rng);
}

TEST(Controllers, SquashedLinearReverseMatchesFiniteDifferences) {
  envs::Rng rng(33);
  check_controller(SquashedPolicyBlock(make_linear(rng, 3, 2), (VectorXd(2) << 2.0, 3.0).finished()), rng);
}

TEST(Controllers, SquashedRbfReverseMatchesFiniteDifferences) {
  envs::Rng rng(34);
  check_controller(SquashedPolicyBlock(make_rbf(rng, 4, 2, 10), (VectorXd(2) << 1.0, 5.0).finished()), rng);
}

TEST(Controllers, RbfFixedHyperparameterRowsHaveZeroGradientAndAreIgnored) {
  envs::Rng rng(35);
  auto con = make_rbf(rng, 3, 2, 6);
  VectorXd p = con->params();
  const Eigen::Index hyp_rows = 5;
  EXPECT_EQ(p(3), 0.0);             // log sf
  EXPECT_EQ(p(4), std::log(0.01));  // log sn
  p(3) = 7.0;
  p(hyp_rows + 4) = -3.0;
  con->set_params(p);
  EXPECT_EQ(con->params()(3), 0.0);
  EXPECT_EQ(con->params()(hyp_rows + 4), std::log(0.01));
  auto tape = con->make_tape();
  const VectorXd m = random_matrix(3, 1, rng);
  const MatrixXd s = random_spd(3, rng);
  const ControlMoments u = con->moments(m, s, tape.get());
  VectorXd dm = VectorXd::Zero(3), dp = VectorXd::Zero(con->num_params());
  MatrixXd ds = MatrixXd::Zero(3, 3);
  con->backward(*tape, ControlMoments{VectorXd::Ones(2), MatrixXd::Ones(2, 2), MatrixXd::Ones(3, 2)}, dm, ds, dp);
  for (Eigen::Index a = 0; a < 2; ++a) {
    EXPECT_EQ(dp(a * hyp_rows + 3), 0.0);
    EXPECT_EQ(dp(a * hyp_rows + 4), 0.0);
  }
  EXPECT_GT(u.S.trace(), 0.0);
}

TEST(Controllers, PointMomentsEqualTheDeterministicAction) {
  envs::Rng rng(36);
  const SquashedPolicyBlock con(make_rbf(rng, 3, 2, 7), (VectorXd(2) << 1.0, 2.0).finished());
  const VectorXd x = random_matrix(3, 1, rng);
  const ControlMoments u = con.moments(x, MatrixXd::Zero(3, 3), nullptr);
  // gp2 adds 1e-6 to the unsquashed variance, so gSin damps the mean by exp(-5e-7).
  EXPECT_TRUE(u.M.isApprox(con.action(x), 2e-6));
  const LinearPolicyBlock lin(random_matrix(2, 3, rng), random_matrix(2, 1, rng));
  EXPECT_TRUE(lin.moments(x, MatrixXd::Zero(3, 3), nullptr).M.isApprox(lin.action(x), 1e-15));
}

TEST(Controllers, LinearParameterOrderIsMatlabUnwrap) {
  const MatrixXd W = (MatrixXd(2, 2) << 1, 2, 3, 4).finished();
  const LinearPolicyBlock lin(W, (VectorXd(2) << 5, 6).finished());
  EXPECT_EQ(lin.params(), (VectorXd(6) << 5, 6, 1, 3, 2, 4).finished());  // [b; W(:)]
}

TEST(Controllers, RejectBadParameters) {
  envs::Rng rng(37);
  auto rbf = make_rbf(rng, 2, 1, 4);
  EXPECT_THROW(rbf->set_params(VectorXd::Zero(3)), std::invalid_argument);
  VectorXd p = rbf->params();
  p(0) = std::nan("");
  EXPECT_THROW(rbf->set_params(p), std::invalid_argument);
  EXPECT_THROW(LinearPolicyBlock(MatrixXd::Zero(2, 3), VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(SquashedPolicyBlock(make_linear(rng, 2, 2), VectorXd::Ones(1)), std::invalid_argument);
}

}  // namespace
}  // namespace safepilco::core::testing
