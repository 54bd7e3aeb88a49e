#include "safepilco/learn/objective.h"

#include <gtest/gtest.h>

#include <cmath>

#include "safepilco/core/gp_factorisation.h"
#include "safepilco/envs/random.h"
#include "trainer_support.h"

namespace safepilco::learn {
namespace {

// A small GP dynamics model on random data: D = 2 states, U = 1 action.
core::GpPosterior small_model(std::uint64_t seed) {
  envs::Rng rng(seed);
  const int points = 30;
  Eigen::MatrixXd X(points, 3), Y(points, 2);
  for (int i = 0; i < points; ++i) {
    for (int c = 0; c < 3; ++c) X(i, c) = rng.normal();
    Y(i, 0) = 0.3 * X(i, 1) + 0.1 * std::sin(X(i, 0));
    Y(i, 1) = 0.5 * X(i, 2) - 0.05 * X(i, 0);
  }
  Eigen::MatrixXd hyp(5, 2);
  hyp << 0.3, 0.2, 0.5, 0.4, 0.1, 0.0, -0.5, -0.3, -4.0, -4.0;
  return core::full_gp_posterior(X, Y, hyp);
}

using testing::literal;

RewardSpec exponential_reward() {
  RewardSpec r;
  r.kind = RewardKind::kExponential;
  r.target = Eigen::Vector2d(1.0, 0.0);
  r.weights = Eigen::Matrix2d::Identity();
  return r;
}

void expect_gradient(PlanningObjective& objective, const Eigen::VectorXd& theta, double rel_tol) {
  const Prediction p = objective.evaluate(theta, true);
  const double eps = 1e-6;
  for (Eigen::Index i = 0; i < theta.size(); ++i) {
    Eigen::VectorXd tp = theta, tm = theta;
    tp(i) += eps;
    tm(i) -= eps;
    const double fd = (objective.evaluate(tp, false).objective - objective.evaluate(tm, false).objective) / (2 * eps);
    EXPECT_NEAR(p.gradient(i), fd, rel_tol * (1.0 + std::abs(fd))) << "parameter " << i;
  }
}

TEST(PlanningObjective, SafeObjectiveGradientMatchesFiniteDifferences) {
  const core::GpPosterior model = small_model(1);
  envs::Rng rng(3);
  RbfController controller = RbfController::reference_init(2, 4, Eigen::VectorXd::Constant(1, 1.5), rng);
  const auto reward = make_planning_reward(exponential_reward(), 2);
  SafeSet set;
  set.count = 1;
  set.clauses[0].count = 2;
  set.clauses[0].literals[0] = literal(0, Relation::kOutside, -0.3f, 0.3f);
  set.clauses[0].literals[1] = literal(1, Relation::kAtMost, 0, 0.8f);
  InitialState x0{Eigen::Vector2d(-0.5, 0.2), 0.05 * Eigen::Matrix2d::Identity()};
  InitialState x1{Eigen::Vector2d(0.5, -0.1), 0.02 * Eigen::Matrix2d::Identity()};
  envs::Rng restart(5);
  controller.randomise(restart);
  const Eigen::VectorXd theta = controller.params();
  // The noise term is constant in theta: the same reverse pass must stay exact with it.
  for (const core::PredictionNoise noise : {core::PredictionNoise::kLatent, core::PredictionNoise::kWithNoise}) {
    PlanningObjective objective(model, controller, *reward, make_safe_region(set, 2), {x0, x1}, 6, /*safe=*/true,
                                noise);
    objective.set_xi(3.0);
    const Prediction p = objective.evaluate(theta, true);
    EXPECT_GT(p.risk, 1e-3);  // the constraint is active, its gradient matters
    EXPECT_LT(p.risk, 0.999);
    EXPECT_EQ(p.step_safe_probability.size(), 7u);
    expect_gradient(objective, theta, 1e-5);
  }
}

TEST(PlanningObjective, PlainObjectiveIsTheReturnAndIgnoresXi) {
  const core::GpPosterior model = small_model(2);
  envs::Rng rng(4);
  LinearController controller = LinearController::reference_init(2, Eigen::VectorXd::Constant(1, 1.0), rng);
  const auto reward = make_planning_reward(exponential_reward(), 2);
  SafeSet set;
  set.count = 1;
  set.clauses[0].count = 1;
  set.clauses[0].literals[0] = literal(0, Relation::kAtMost, 0, 0.5f);
  PlanningObjective objective(model, controller, *reward, make_safe_region(set, 2),
                              {{Eigen::Vector2d(0.0, 0.1), 0.1 * Eigen::Matrix2d::Identity()}}, 5, /*safe=*/false,
                              core::PredictionNoise::kLatent);
  objective.set_xi(100.0);
  const Prediction p = objective.evaluate(controller.params(), true);
  EXPECT_DOUBLE_EQ(p.objective, p.predicted_return);
  EXPECT_GT(p.risk, 0.0);  // still reported
  expect_gradient(objective, controller.params(), 1e-5);
}

TEST(PlanningObjective, RewardInPlanningCoordinatesEqualsRawReward) {
  const Eigen::Vector2d mean(1.0, -2.0), sd(2.0, 0.5);
  RewardSpec exp_spec = exponential_reward();
  exp_spec.weights << 2.0, 0.3, 0.3, 1.0;
  RewardSpec lin;
  lin.kind = RewardKind::kLinear;
  lin.weights = Eigen::Vector2d(0.7, -1.2);
  RewardSpec combined;
  combined.kind = RewardKind::kCombined;
  combined.parts = {exp_spec, lin};
  combined.coefficients = {2.0, -0.5};
  const Eigen::Vector2d x(0.4, -1.7);  // raw
  const Eigen::Vector2d z = ((x - mean).array() / sd.array()).matrix();
  const Eigen::Matrix2d zero = Eigen::Matrix2d::Zero();
  for (const RewardSpec& spec : {exp_spec, lin, combined}) {
    const auto raw = make_planning_reward(spec, 2);
    const auto planning = make_planning_reward(spec, 2, mean, sd);
    EXPECT_NEAR(planning->moments(z, zero).mean + reward_offset(spec, mean, sd), raw->moments(x, zero).mean, 1e-12);
  }
}

// Weights stated in planning units (the scripts' normalised W and w) give the reward of the raw
// weights W_raw = diag(1/std) W diag(1/std), w_raw = w / std: same value, same offset.
TEST(PlanningObjective, NormalisedWeightsEqualTheirRawConversion) {
  const Eigen::Vector2d mean(1.0, -2.0), sd(2.0, 0.5);
  RewardSpec exp_n = exponential_reward();
  exp_n.weights << 0.5, 0.0, 0.0, 0.1;
  exp_n.weights_normalised = true;
  RewardSpec exp_raw = exp_n;
  exp_raw.weights_normalised = false;
  exp_raw.weights = sd.cwiseInverse().asDiagonal() * exp_n.weights * sd.cwiseInverse().asDiagonal();
  RewardSpec lin_n;
  lin_n.kind = RewardKind::kLinear;
  lin_n.weights = Eigen::Vector2d(0.7, -1.2);
  lin_n.weights_normalised = true;
  RewardSpec lin_raw = lin_n;
  lin_raw.weights_normalised = false;
  lin_raw.weights = Eigen::Vector2d(0.7 / sd(0), -1.2 / sd(1));
  const Eigen::Vector2d z(0.3, -0.8);
  const Eigen::Matrix2d S = (Eigen::Matrix2d() << 0.2, 0.05, 0.05, 0.1).finished();
  for (const auto& [normalised, raw] : {std::pair{exp_n, exp_raw}, std::pair{lin_n, lin_raw}}) {
    const auto a = make_planning_reward(normalised, 2, mean, sd);
    const auto b = make_planning_reward(raw, 2, mean, sd);
    EXPECT_NEAR(a->moments(z, S).mean, b->moments(z, S).mean, 1e-12);
    EXPECT_NEAR(reward_offset(normalised, mean, sd), reward_offset(raw, mean, sd), 1e-12);
  }
}

TEST(PlanningObjective, RejectsInconsistentRewards) {
  RewardSpec r = exponential_reward();
  r.target = Eigen::Vector3d::Zero();
  EXPECT_THROW(make_planning_reward(r, 2), std::invalid_argument);
  RewardSpec c;
  c.kind = RewardKind::kCombined;
  c.parts = {exponential_reward()};
  EXPECT_THROW(make_planning_reward(c, 2), std::invalid_argument);
}

}  // namespace
}  // namespace safepilco::learn
