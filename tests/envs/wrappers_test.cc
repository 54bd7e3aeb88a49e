// Normalisation, action repeat (SUBS) and time limit, checked against the bare environment.
#include "safepilco/envs/wrappers.h"

#include <gtest/gtest.h>

#include "safepilco/envs/linear_cars.h"
#include "safepilco/envs/mountain_car.h"

namespace safepilco::envs {
namespace {

Eigen::VectorXd scalar(double a) { return Eigen::VectorXd::Constant(1, a); }

TEST(NormalisedEnv, ObservationsAreStandardised) {
  const Eigen::Vector4d mean(-3.0, 1.0, -2.5, 1.0);
  const Eigen::Vector4d std(2.0, 0.1, 1.5, 0.05);
  NormalisedEnv env(std::make_unique<LinearCars>(), mean, std);
  LinearCars raw;
  const Eigen::VectorXd z0 = env.reset(3);
  const Eigen::VectorXd x0 = raw.reset(3);
  EXPECT_TRUE(z0.isApprox(((x0 - mean).array() / std.array()).matrix(), 1e-15));
  const StepResult z = env.step(scalar(0.1));
  const StepResult x = raw.step(scalar(0.1));
  EXPECT_TRUE(z.observation.isApprox(((x.observation - mean).array() / std.array()).matrix()));
  EXPECT_TRUE(env.denormalise(z.observation).isApprox(x.observation, 1e-14));
  EXPECT_EQ(z.reward, x.reward);
  EXPECT_EQ(env.action_space().high, raw.action_space().high);  // actions are not normalised
}

TEST(NormalisedEnv, BoundsAreMapped) {
  const Eigen::Vector2d mean(-0.5, 0.0);
  const Eigen::Vector2d std(0.2, 0.01);
  NormalisedEnv env(std::make_unique<MountainCar>(), mean, std);
  const Box box = env.observation_space();
  EXPECT_DOUBLE_EQ(box.low[0], (-1.2 + 0.5) / 0.2);
  EXPECT_DOUBLE_EQ(box.high[1], 0.07 / 0.01);
}

TEST(NormalisedEnv, RejectsBadStatistics) {
  EXPECT_THROW(NormalisedEnv(std::make_unique<MountainCar>(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()),
               std::invalid_argument);
  EXPECT_THROW(NormalisedEnv(std::make_unique<MountainCar>(), Eigen::Vector2d::Zero(), Eigen::Vector2d(1.0, 0.0)),
               std::invalid_argument);
  EXPECT_THROW(NormalisedEnv(std::make_unique<MountainCar>(), Eigen::Vector2d(NAN, 0.0), Eigen::Vector2d::Ones()),
               std::invalid_argument);
  EXPECT_THROW(NormalisedEnv(nullptr, Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones()), std::invalid_argument);
}

TEST(TimeLimit, TruncatesAtTheLimitAndResets) {
  TimeLimit env(std::make_unique<LinearCars>(), 3);
  env.reset(0);
  EXPECT_FALSE(env.step(scalar(0.0)).truncated);
  EXPECT_FALSE(env.step(scalar(0.0)).truncated);
  const StepResult r = env.step(scalar(0.0));
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(env.elapsed_steps(), 3);
  env.reset();
  EXPECT_EQ(env.elapsed_steps(), 0);
  EXPECT_FALSE(env.step(scalar(0.0)).truncated);
  EXPECT_THROW(TimeLimit(std::make_unique<LinearCars>(), 0), std::invalid_argument);
}

}  // namespace
}  // namespace safepilco::envs
