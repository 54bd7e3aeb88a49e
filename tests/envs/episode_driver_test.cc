// EpisodeDriver: the action repeat of training, eval and PIL, and violations counted on every
// state the plant reports, including those between two decisions.
#include "safepilco/envs/episode_driver.h"

#include "safepilco/envs/mountain_car.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

namespace safepilco::envs {
namespace {

// A 1-D plant that reports a scripted sequence of states (reward = the step's index, done after
// the last one), whatever the action.
class ScriptedPlant final : public envs::Env {
 public:
  explicit ScriptedPlant(std::vector<double> states) : states_(std::move(states)) {}
  Eigen::VectorXd reset(std::optional<std::uint64_t>) override {
    next_ = 1;
    return Eigen::VectorXd::Constant(1, states_[0]);
  }
  envs::StepResult step(const Eigen::VectorXd&) override {
    ++steps;
    envs::StepResult r;
    r.observation = Eigen::VectorXd::Constant(1, states_[next_]);
    r.reward = static_cast<double>(next_);
    r.truncated = next_ + 1 == states_.size();
    ++next_;
    return r;
  }
  envs::Box observation_space() const override {
    return {Eigen::VectorXd::Constant(1, -9.0), Eigen::VectorXd::Constant(1, 9.0)};
  }
  envs::Box action_space() const override {
    return {Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0)};
  }
  std::string name() const override { return "scripted"; }
  int steps = 0;

 private:
  std::vector<double> states_;
  std::size_t next_ = 1;
};

// |x| <= 1.
SafeSet unit_interval() {
  SafeSet set;
  set.count = 1;
  set.clauses[0].count = 1;
  set.clauses[0].literals[0].dim = 0;
  set.clauses[0].literals[0].relation = Relation::kInside;
  set.clauses[0].literals[0].lo = -1.0f;
  set.clauses[0].literals[0].hi = 1.0f;
  return set;
}

const Eigen::VectorXd kAction = Eigen::VectorXd::Zero(1);

TEST(EpisodeDriver, CountsAViolationBetweenTwoDecisions) {
  // Decisions see 0.0, 0.3, 0.2; the sub-step state 2.0 lies between the first two.
  ScriptedPlant plant({0.0, 2.0, 0.3, 0.5, 0.2, 0.1, 0.0});
  const SafeSet safe = unit_interval();
  EpisodeDriver monitored(plant, 2, safe);
  EXPECT_EQ(monitored.reset(0)[0], 0.0);
  const envs::StepResult first = monitored.apply(kAction);
  EXPECT_EQ(first.observation[0], 0.3);
  EXPECT_EQ(first.reward, 1.0 + 2.0);  // summed over the two env steps
  EXPECT_EQ(monitored.violations(), 1);
  EXPECT_EQ(monitored.apply(kAction).observation[0], 0.2);
  EXPECT_EQ(monitored.violations(), 1);
  EXPECT_EQ(plant.steps, 4);
  EXPECT_EQ(monitored.env_steps(), 4);
  EXPECT_EQ(monitored.episode_return(), 1.0 + 2.0 + 3.0 + 4.0);
}

TEST(EpisodeDriver, ChecksTheResetStateAndStartsEachEpisodeAtZero) {
  ScriptedPlant plant({5.0, 0.0, 0.0});
  const SafeSet safe = unit_interval();
  EpisodeDriver monitored(plant, 1, safe);
  monitored.reset(0);
  EXPECT_EQ(monitored.violations(), 1);
  monitored.apply(kAction);
  monitored.reset(1);
  EXPECT_EQ(monitored.violations(), 1);  // only the new reset state
  EXPECT_EQ(monitored.env_steps(), 0);
  EXPECT_EQ(monitored.episode_return(), 0.0);
}

TEST(EpisodeDriver, StopsRepeatingWhenTheEpisodeEnds) {
  ScriptedPlant plant({0.0, 0.1, 3.0});
  const SafeSet safe = unit_interval();
  EpisodeDriver monitored(plant, 5, safe);
  monitored.reset(0);
  const envs::StepResult r = monitored.apply(kAction);
  EXPECT_TRUE(r.truncated);
  EXPECT_EQ(plant.steps, 2);
  EXPECT_EQ(r.observation[0], 3.0);
  EXPECT_EQ(monitored.violations(), 1);
}

TEST(EpisodeDriver, EmptySafeSetCountsNothingAndSubsMustBePositive) {
  ScriptedPlant plant({5.0, 6.0, 7.0});
  const SafeSet none;
  EpisodeDriver monitored(plant, 1, none);
  monitored.reset(0);
  monitored.apply(kAction);
  EXPECT_EQ(monitored.violations(), 0);
  try {
    EpisodeDriver(plant, 0, none);
    ADD_FAILURE() << "subs = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "episode driver: subs must be at least 1, got 0");
  }
}

TEST(EpisodeDriver, RepeatsAndSumsRewardsOnARealPlant) {
  MountainCar car;
  MountainCar raw;
  const SafeSet none;
  EpisodeDriver driver(car, 5, none);
  driver.reset(8);
  raw.reset(8);
  const Eigen::VectorXd push = Eigen::VectorXd::Constant(1, 0.5);
  const StepResult r = driver.apply(push);
  double total = 0.0;
  StepResult last;
  for (int i = 0; i < 5; ++i) {
    last = raw.step(push);
    total += last.reward;
  }
  EXPECT_EQ(r.observation, last.observation);
  EXPECT_DOUBLE_EQ(r.reward, total);
}

TEST(EpisodeDriver, StopsAtTheGoalOfARealPlant) {
  MountainCar car;
  const SafeSet none;
  EpisodeDriver driver(car, 5, none);
  driver.reset(0);
  car.set_state({0.449, 0.02});  // reaches the goal on the first sub-step
  const StepResult r = driver.apply(Eigen::VectorXd::Constant(1, 1.0));
  EXPECT_TRUE(r.terminated);
  EXPECT_DOUBLE_EQ(r.reward, 100.0 - 0.1);  // one sub-step only
  EXPECT_EQ(driver.env_steps(), 1);
}

TEST(EpisodeDriver, ANonFiniteStateIsAnErrorNamingThePlant) {
  ScriptedPlant plant({0.0, NAN, 0.0});
  const SafeSet none;
  EpisodeDriver driver(plant, 1, none);
  driver.reset(0);
  try {
    driver.apply(kAction);
    ADD_FAILURE() << "a NaN state was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "environment scripted returned a non-finite state");
  }
}

// The safe set is checked in float32, as the device's gate sees the state: 1 + 1e-9 rounds to
// 1.0f, inside |x| <= 1.
TEST(EpisodeDriver, ChecksTheSafeSetAsTheGateSeesTheState) {
  ScriptedPlant plant({1.0 + 1e-9, 1.0 + 1e-6, 0.0});
  const SafeSet safe = unit_interval();
  EpisodeDriver driver(plant, 1, safe);
  driver.reset(0);
  EXPECT_EQ(driver.violations(), 0);
  driver.apply(kAction);
  EXPECT_EQ(driver.violations(), 1);
}

}  // namespace
}  // namespace safepilco::envs
