// MonitoredPlant: the action repeat of eval and PIL, and violations counted on every state the
// plant reports, including those between two decisions.
#include "safepilco/pil/monitored_plant.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <utility>
#include <vector>

namespace safepilco::pil {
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
  envs::Box observation_space() const override { return {Eigen::VectorXd::Constant(1, -9.0), Eigen::VectorXd::Constant(1, 9.0)}; }
  envs::Box action_space() const override { return {Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0)}; }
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

TEST(MonitoredPlant, CountsAViolationBetweenTwoDecisions) {
  // Decisions see 0.0, 0.3, 0.2; the sub-step state 2.0 lies between the first two.
  ScriptedPlant plant({0.0, 2.0, 0.3, 0.5, 0.2, 0.1, 0.0});
  const SafeSet safe = unit_interval();
  MonitoredPlant monitored(plant, 2, safe);
  EXPECT_EQ(monitored.reset(0)[0], 0.0);
  const envs::StepResult first = monitored.apply(kAction);
  EXPECT_EQ(first.observation[0], 0.3);
  EXPECT_EQ(first.reward, 1.0 + 2.0);  // summed over the two env steps
  EXPECT_EQ(monitored.violations(), 1);
  EXPECT_EQ(monitored.apply(kAction).observation[0], 0.2);
  EXPECT_EQ(monitored.violations(), 1);
  EXPECT_EQ(plant.steps, 4);
}

TEST(MonitoredPlant, ChecksTheResetStateAndStartsEachEpisodeAtZero) {
  ScriptedPlant plant({5.0, 0.0, 0.0});
  const SafeSet safe = unit_interval();
  MonitoredPlant monitored(plant, 1, safe);
  monitored.reset(0);
  EXPECT_EQ(monitored.violations(), 1);
  monitored.apply(kAction);
  monitored.reset(1);
  EXPECT_EQ(monitored.violations(), 1);  // only the new reset state
}

TEST(MonitoredPlant, StopsRepeatingWhenTheEpisodeEnds) {
  ScriptedPlant plant({0.0, 0.1, 3.0});
  const SafeSet safe = unit_interval();
  MonitoredPlant monitored(plant, 5, safe);
  monitored.reset(0);
  const envs::StepResult r = monitored.apply(kAction);
  EXPECT_TRUE(r.truncated);
  EXPECT_EQ(plant.steps, 2);
  EXPECT_EQ(r.observation[0], 3.0);
  EXPECT_EQ(monitored.violations(), 1);
}

TEST(MonitoredPlant, EmptySafeSetCountsNothingAndSubsMustBePositive) {
  ScriptedPlant plant({5.0, 6.0, 7.0});
  const SafeSet none;
  MonitoredPlant monitored(plant, 1, none);
  monitored.reset(0);
  monitored.apply(kAction);
  EXPECT_EQ(monitored.violations(), 0);
  try {
    MonitoredPlant(plant, 0, none);
    ADD_FAILURE() << "subs = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "monitored plant: subs must be at least 1, got 0");
  }
}

}  // namespace
}  // namespace safepilco::pil
