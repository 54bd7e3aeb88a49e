// Finite-difference checks of every analytic derivative in GP fitting: full-GP and FITC nlml
// (hyperparameters and inducing inputs), the softplus/prior objective, the hypCurb penalty.
#include <gtest/gtest.h>

#include "fit_common.h"
#include "fitc.h"
#include "full_gp.h"
#include "safepilco/gp/matlab_gp.h"
#include "test_data.h"

namespace safepilco::gp {
namespace {

using testing::central_difference;
using testing::gradient_error;

constexpr double kFdTol = 1e-6;

struct Problem {
  Eigen::MatrixXd X;
  Eigen::VectorXd y;
  Eigen::MatrixXd Z;
  Eigen::VectorXd h;
};

Problem make_problem(Eigen::Index n, Eigen::Index D, Eigen::Index M) {
  Problem p;
  p.X = testing::uniform_matrix(n, D, 11, -2.0, 2.0);
  p.y = testing::smooth_targets(p.X, 1, 12, 0.05).col(0);
  p.Z = testing::uniform_matrix(M, D, 13, -2.0, 2.0);
  p.h.resize(D + 2);
  p.h.head(D) = testing::uniform_matrix(D, 1, 14, -0.3, 0.6);
  p.h(D) = 0.2;
  p.h(D + 1) = -1.5;
  return p;
}

TEST(GradientCheck, FullGpNlmlInLogHyp) {
  const Problem p = make_problem(25, 3, 0);
  detail::FullGpWorkspace ws;
  const auto f = [&](const Eigen::VectorXd& h) { return detail::full_gp_nlml(p.X, p.y, h, nullptr, false, ws).nlml; };
  const detail::FullGpEval e = detail::full_gp_nlml(p.X, p.y, p.h, nullptr, true, ws);
  ASSERT_TRUE(e.ok);
  EXPECT_LT(gradient_error(e.dnlml, central_difference(f, p.h)), kFdTol);
}

TEST(GradientCheck, FitcNlmlInLogHypAndInducingInputs) {
  const Problem p = make_problem(40, 3, 8);
  detail::FitcWorkspace fws;
  const detail::FitcEval e = detail::fitc_nlml(p.X, p.y, p.Z, p.h, 1e-6, nullptr, true, true, fws);
  ASSERT_TRUE(e.ok);
  const auto in_h = [&](const Eigen::VectorXd& h) {
    return detail::fitc_nlml(p.X, p.y, p.Z, h, 1e-6, nullptr, false, false, fws).nlml;
  };
  EXPECT_LT(gradient_error(e.dnlml_dh, central_difference(in_h, p.h)), kFdTol);
  const auto in_z = [&](const Eigen::VectorXd& z) {
    const Eigen::MatrixXd Z = z.reshaped(p.Z.rows(), p.Z.cols());
    return detail::fitc_nlml(p.X, p.y, Z, p.h, 1e-6, nullptr, false, false, fws).nlml;
  };
  EXPECT_LT(gradient_error(e.dnlml_dZ.reshaped(), central_difference(in_z, p.Z.reshaped())), kFdTol);
}

// The minimised objective nlml(h(u)) - log prior(theta(u)), trained and fixed noise.
class PenalisedObjective : public ::testing::TestWithParam<double> {};

TEST_P(PenalisedObjective, GradientInUnconstrainedCoordinates) {
  const Problem p = make_problem(25, 3, 0);
  detail::FullGpWorkspace ws;
  const detail::HyperTransform t(3, GetParam(), 1e-6, HyperPriors{});
  const Eigen::VectorXd u = t.from_log_hyp(p.h);
  const auto objective = [&](const Eigen::VectorXd& uu, Eigen::VectorXd& g) {
    const detail::FullGpEval e = detail::full_gp_nlml(p.X, p.y, t.to_log_hyp(uu), nullptr, true, ws);
    return detail::penalised_objective(t, {e.ok, e.nlml, e.dnlml, 0}, uu, g);
  };
  Eigen::VectorXd g(u.size());
  objective(u, g);
  const auto f = [&](const Eigen::VectorXd& uu) {
    Eigen::VectorXd scratch(uu.size());
    return objective(uu, scratch);
  };
  EXPECT_LT(gradient_error(g, central_difference(f, u)), kFdTol);
}

INSTANTIATE_TEST_SUITE_P(Noise, PenalisedObjective, ::testing::Values(-1.0, 0.02));

TEST(GradientCheck, HypCurbPenaltyAwayFromTheReference) {
  // Far enough from std(inputs) that the power-30 penalty matters.
  const Problem p = make_problem(20, 2, 0);
  Eigen::MatrixXd hyp(4, 1);
  hyp << 5.5, -4.0, 4.0, -3.5;
  const Eigen::MatrixXd Y = p.y;
  const CurbSettings curb = train_curb_settings(p.X);
  const auto f = [&](const Eigen::VectorXd& h) { return matlab_hyp_curb(p.X, Y, h, curb).nlml(0); };
  const MatlabNlml r = matlab_hyp_curb(p.X, Y, hyp, curb);
  const Eigen::VectorXd fd = central_difference(f, hyp.col(0), 1e-7);
  EXPECT_LT((r.dnlml.col(0) - fd).cwiseAbs().maxCoeff() / fd.cwiseAbs().maxCoeff(), kFdTol);
  EXPECT_GT(r.nlml(0) - matlab_gpr(p.X, Y, hyp).nlml(0), 1.0);  // the penalty is active
}

}  // namespace
}  // namespace safepilco::gp
