// Native tasks against the published dynamics (environments.md sections 2, 3, 9.1, 9.2). The
// expected numbers come from the formulas evaluated independently (Python) or from the document.
#include <gtest/gtest.h>

#include <cmath>

#include "safepilco/envs/bas.h"
#include "safepilco/envs/linear_cars.h"
#include "safepilco/envs/mountain_car.h"
#include "safepilco/envs/pendulum.h"

namespace safepilco::envs {
namespace {

Eigen::VectorXd scalar(double a) { return Eigen::VectorXd::Constant(1, a); }

TEST(MountainCar, OneStepMatchesPublishedDynamics) {
  MountainCar env;
  env.set_state({-0.5, 0.0});
  const StepResult r = env.step(scalar(1.0));
  EXPECT_DOUBLE_EQ(r.observation[0], -0.49867684300416926);
  EXPECT_DOUBLE_EQ(r.observation[1], 0.0013231569958307428);
  EXPECT_DOUBLE_EQ(r.reward, -0.1);
  EXPECT_FALSE(r.terminated);
}

TEST(MountainCar, ForceIsClippedButTheRewardUsesTheRawAction) {
  MountainCar clipped;
  MountainCar unit;
  clipped.set_state({-0.5, 0.01});
  unit.set_state({-0.5, 0.01});
  const StepResult a = clipped.step(scalar(2.0));
  const StepResult b = unit.step(scalar(1.0));
  EXPECT_EQ(a.observation, b.observation);
  EXPECT_DOUBLE_EQ(a.reward, -0.4);
}

TEST(MountainCar, InelasticLeftWallAndSpeedLimit) {
  MountainCar env;
  env.set_state({-1.19, -0.07});
  StepResult r = env.step(scalar(-1.0));
  EXPECT_EQ(r.observation[0], MountainCar::kMinPosition);
  EXPECT_EQ(r.observation[1], 0.0);
  env.set_state({M_PI / 6.0, 0.0699});  // cos(3x) = 0: the force alone exceeds the limit
  r = env.step(scalar(1.0));
  EXPECT_EQ(r.observation[1], MountainCar::kMaxSpeed);
}

TEST(MountainCar, GoalTerminatesWithBonus) {
  MountainCar env;
  env.set_state({0.44, 0.05});
  const StepResult r = env.step(scalar(0.5));
  EXPECT_TRUE(r.terminated);
  EXPECT_DOUBLE_EQ(r.reward, 100.0 - 0.1 * 0.25);
}

TEST(MountainCar, ResetRangeAndReproducibility) {
  MountainCar a;
  MountainCar b;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const Eigen::VectorXd x = a.reset(seed);
    EXPECT_GE(x[0], -0.6);
    EXPECT_LT(x[0], -0.4);
    EXPECT_EQ(x[1], 0.0);
    EXPECT_EQ(x, b.reset(seed));
  }
}

TEST(Pendulum, AngleNormalizeFollowsPythonModulo) {
  EXPECT_NEAR(angle_normalize(0.5), 0.5, 1e-15);
  EXPECT_NEAR(angle_normalize(-0.5), -0.5, 1e-15);
  EXPECT_NEAR(angle_normalize(3.0 * M_PI / 2.0), -M_PI / 2.0, 1e-15);
  EXPECT_NEAR(angle_normalize(-3.0 * M_PI / 2.0), M_PI / 2.0, 1e-15);
  EXPECT_NEAR(angle_normalize(M_PI), -M_PI, 1e-15);
  EXPECT_NEAR(angle_normalize(7.0), 7.0 - 2.0 * M_PI, 1e-15);
}

TEST(Pendulum, OneStepMatchesV0Dynamics) {
  Pendulum env;
  env.set_state({-M_PI + 0.01, 0.005});
  const StepResult r = env.step(scalar(1.5));
  EXPECT_DOUBLE_EQ(env.state()[0], -3.1204676473398245);
  EXPECT_DOUBLE_EQ(env.state()[1], 0.22250012499937516);
  EXPECT_DOUBLE_EQ(r.reward, -9.809125048017565);  // cost of the state before the step
  EXPECT_DOUBLE_EQ(r.observation[0], std::cos(-3.1204676473398245));
  EXPECT_DOUBLE_EQ(r.observation[1], std::sin(-3.1204676473398245));
  EXPECT_FALSE(r.terminated);
}

TEST(Pendulum, PositionUsesTheUnclippedVelocity) {
  Pendulum env;
  env.set_state({0.3, 7.9});
  env.step(scalar(2.0));
  EXPECT_DOUBLE_EQ(env.state()[0], 0.7210820077498004);  // with theta_dot' = 8.42, unclipped
  EXPECT_EQ(env.state()[1], Pendulum::kMaxSpeed);
}

TEST(Pendulum, TorqueIsClipped) {
  Pendulum a;
  Pendulum b;
  a.set_state({1.0, 0.0});
  b.set_state({1.0, 0.0});
  const StepResult ra = a.step(scalar(5.0));
  const StepResult rb = b.step(scalar(2.0));
  EXPECT_EQ(a.state(), b.state());
  EXPECT_EQ(ra.reward, rb.reward);
}

TEST(Pendulum, SwingUpResetStartsHangingNearlyStill) {
  Pendulum env(Pendulum::Reset::kSwingUp);
  EXPECT_EQ(env.name(), "pendulum-swingup");
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const Eigen::VectorXd obs = env.reset(seed);
    EXPECT_GE(env.state()[0], -M_PI);
    EXPECT_LT(env.state()[0], -M_PI + 0.01 * M_PI);
    EXPECT_GE(env.state()[1], 0.0);
    EXPECT_LT(env.state()[1], 0.01);
    EXPECT_NEAR(obs[0], -1.0, 1e-3);
    EXPECT_NEAR(obs[1], 0.0, 0.032);
  }
}

TEST(Pendulum, UniformResetCoversTheCircle) {
  Pendulum env(Pendulum::Reset::kUniform);
  double min_theta = 10.0;
  double max_theta = -10.0;
  for (std::uint64_t seed = 0; seed < 500; ++seed) {
    env.reset(seed);
    min_theta = std::min(min_theta, env.state()[0]);
    max_theta = std::max(max_theta, env.state()[0]);
    EXPECT_LE(std::abs(env.state()[1]), 1.0);
  }
  EXPECT_LT(min_theta, -3.0);
  EXPECT_GT(max_theta, 3.0);
}

TEST(LinearCars, StepIsTheDiscreteLinearModel) {
  LinearCars env;
  env.set_state({-6.0, 1.0, -5.0, 1.2});
  const StepResult r = env.step(scalar(0.3));
  EXPECT_DOUBLE_EQ(r.observation[0], -5.5);
  EXPECT_DOUBLE_EQ(r.observation[1], 0.9995 + 0.15);
  EXPECT_DOUBLE_EQ(r.observation[2], -4.4);
  EXPECT_DOUBLE_EQ(r.observation[3], 1.2);
  EXPECT_EQ(r.reward, -1.0);
  EXPECT_FALSE(r.terminated);
  env.set_state({-0.2, 1.0, -5.0, 1.0});
  EXPECT_EQ(env.step(scalar(0.0)).reward, 1.0);  // x1 = 0.3 >= 0 after the step
}

TEST(LinearCars, ActionClippedToActuatorRange) {
  LinearCars env;
  env.set_state({0.0, 0.0, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(env.step(scalar(1.0)).observation[1], 0.2);
}

TEST(LinearCars, ResetNoiseAndCollisionSet) {
  LinearCars env;
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  Eigen::Vector4d sum_sq = Eigen::Vector4d::Zero();
  const int n = 4000;
  for (int seed = 0; seed < n; ++seed) {
    const Eigen::Vector4d d = env.reset(static_cast<std::uint64_t>(seed)) - Eigen::Vector4d(-6.0, 1.0, -5.0, 1.0);
    sum += d;
    sum_sq += d.cwiseProduct(d);
  }
  const Eigen::Vector4d mean = sum / n;
  const Eigen::Vector4d std = (sum_sq / n - mean.cwiseProduct(mean)).cwiseSqrt();
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(mean[i], 0.0, 0.002);
    EXPECT_NEAR(std[i], 0.03, 0.0015);
  }
  EXPECT_TRUE(LinearCars::collision(Eigen::Vector4d(0.5, 1.0, -0.9, 1.0)));
  EXPECT_FALSE(LinearCars::collision(Eigen::Vector4d(0.5, 1.0, -1.1, 1.0)));
  EXPECT_FALSE(LinearCars::collision(Eigen::Vector4d(1.0, 1.0, 0.0, 1.0)));
}

Bas::Vector7d bas_x0() { return (Bas::Vector7d() << 15, 20, 18, 18, 18, 18, 18).finished(); }

TEST(Bas, MatricesReproduceThePublishedSanityChecks) {
  const Bas::Vector7d forcing = Bas::B() * 20.0 + Bas::F() * Bas::disturbance_mean();
  const Bas::Vector7d one_step = Bas::A() * bas_x0() + forcing;
  const Bas::Vector7d expected =
      (Bas::Vector7d() << 15.9706, 19.7535, 17.5718, 17.8138, 17.7275, 17.9891, 17.9437).finished();
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(one_step[i], expected[i], 1e-4) << i;

  const Bas::Vector7d steady = (Bas::Matrix7d::Identity() - Bas::A()).lu().solve(forcing);
  const Bas::Vector7d steady_expected =
      (Bas::Vector7d() << 18.517, 17.817, 15.393, 14.624, 17.069, 16.650, 18.234).finished();
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(steady[i], steady_expected[i], 2e-3) << i;

  Bas::Vector7d x = bas_x0();
  for (int k = 0; k < 48; ++k) x = Bas::A() * x + forcing;
  EXPECT_NEAR(x[0], 18.6, 0.05);
  EXPECT_NEAR(x[1], 18.0, 0.05);

  const Eigen::VectorXcd eig = Bas::A().eigenvalues();
  EXPECT_LT(eig.cwiseAbs().maxCoeff(), 0.97);  // stable; the largest is 0.9627
  EXPECT_NEAR(eig.cwiseAbs().maxCoeff(), 0.9627, 1e-4);
}

TEST(Bas, ActionMapsToSupplyAirAffinely) {
  Bas low;
  Bas high;
  low.reset(9);
  high.reset(9);
  low.set_state(bas_x0());
  high.set_state(bas_x0());
  const StepResult a = low.step(scalar(-0.5));
  const StepResult b = high.step(scalar(0.5));
  // Same seed, same disturbances: the difference is B * (T_sa(0.5) - T_sa(-0.5)) = B * 10.
  const Eigen::VectorXd diff = b.observation - a.observation;
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(diff[i], 10.0 * Bas::B()[i], 1e-12) << i;
  EXPECT_EQ(Bas::supply_air_temperature(1.0), 30.0);
}

TEST(Bas, ExplorationRangeDecision) {
  Bas policy_range;
  Bas reference(Bas::Exploration::kReference);
  EXPECT_EQ(policy_range.action_space().high[0], 1.0);
  EXPECT_EQ(reference.action_space().high[0], 10.0);
  Bas clipped;
  Bas unit;
  clipped.reset(1);
  unit.reset(1);
  EXPECT_EQ(clipped.step(scalar(5.0)).observation, unit.step(scalar(1.0)).observation);
  Bas wide(Bas::Exploration::kReference);
  Bas wide_unit(Bas::Exploration::kReference);
  wide.reset(1);
  wide_unit.reset(1);
  const Eigen::VectorXd d = wide.step(scalar(5.0)).observation - wide_unit.step(scalar(1.0)).observation;
  EXPECT_NEAR(d[0], 40.0 * Bas::B()[0], 1e-12);  // T_sa = 70 vs 30 degC, as the reference
}

TEST(Bas, DisturbancesHaveThePublishedDistribution) {
  Bas env;
  env.reset(123);
  const Bas::Vector7d mean_next = Bas::A() * bas_x0() + Bas::B() * 20.0 + Bas::F() * Bas::disturbance_mean();
  const Bas::Matrix7d cov =
      Bas::F() * Bas::disturbance_std().array().square().matrix().asDiagonal() * Bas::F().transpose();
  const int n = 4000;
  Bas::Vector7d sum = Bas::Vector7d::Zero();
  Bas::Vector7d sum_sq = Bas::Vector7d::Zero();
  for (int k = 0; k < n; ++k) {
    env.set_state(bas_x0());
    const Bas::Vector7d d = env.step(scalar(0.0)).observation - mean_next;
    sum += d;
    sum_sq += d.cwiseProduct(d);
  }
  for (int i = 0; i < 7; ++i) {
    const double sd = std::sqrt(cov(i, i));
    EXPECT_NEAR(sum[i] / n, 0.0, 4.0 * sd / std::sqrt(n) + 1e-12) << i;
    if (sd > 0) {
      EXPECT_NEAR(std::sqrt(sum_sq[i] / n) / sd, 1.0, 0.06) << i;
    }
  }
}

TEST(Bas, ResetRewardAndSeeds) {
  Bas a;
  Bas b;
  const Eigen::VectorXd x = a.reset(77);
  EXPECT_EQ(x, b.reset(77));
  EXPECT_LT((x - bas_x0()).cwiseAbs().maxCoeff(), 0.06);
  EXPECT_GT((x - bas_x0()).cwiseAbs().maxCoeff(), 0.0);
  const StepResult r = a.step(scalar(0.2));
  EXPECT_EQ(r.observation, b.step(scalar(0.2)).observation);
  const double e1 = r.observation[0] - 20.0;
  const double e2 = r.observation[1] - 20.0;
  EXPECT_DOUBLE_EQ(r.reward, -(e1 * e1 + e2 * e2) / 10.0);
  EXPECT_FALSE(r.terminated);
}

TEST(NativeEnvs, RejectBadActionsAndStepBeforeReset) {
  MountainCar car;
  Pendulum pendulum;
  LinearCars cars;
  Bas bas;
  std::vector<Env*> envs = {&car, &pendulum, &cars, &bas};
  for (Env* env : envs) {
    EXPECT_THROW(env->step(scalar(0.0)), std::logic_error) << env->name();
    env->reset(0);
    EXPECT_THROW(env->step(Eigen::VectorXd::Zero(2)), std::invalid_argument) << env->name();
    EXPECT_THROW(env->step(scalar(std::nan(""))), std::invalid_argument) << env->name();
    EXPECT_THROW(env->step(scalar(INFINITY)), std::invalid_argument) << env->name();
  }
}

}  // namespace
}  // namespace safepilco::envs
