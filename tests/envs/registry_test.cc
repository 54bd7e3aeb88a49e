// Every task by name and alias, with the dimensions of environments.md section 10.
#include <gtest/gtest.h>

#include <set>

#include "safepilco/envs/registry.h"
#include "safepilco/envs/wrappers.h"

namespace safepilco::envs {
namespace {

struct Expected {
  const char* name;
  Eigen::Index state_dim;
  Eigen::Index action_dim;
};

const Expected kPaperTasks[] = {
    {"mountain-car", 2, 1}, {"inverted-pendulum", 4, 1}, {"pendulum-swingup", 3, 1},
    {"double-pendulum", 6, 1}, {"swimmer", 8, 2}, {"safe-cars", 4, 1}, {"bas", 7, 1},
    {"safe-swimmer", 9, 2},
};

TEST(Registry, CreatesEveryPaperTaskWithItsDimensions) {
  for (const Expected& task : kPaperTasks) {
    SCOPED_TRACE(task.name);
    std::unique_ptr<Env> env = make_env(task.name);
    EXPECT_EQ(env->name(), task.name);
    EXPECT_EQ(env->observation_space().dim(), task.state_dim);
    ASSERT_EQ(env->action_space().dim(), task.action_dim);
    EXPECT_TRUE(env->action_space().bounded());
    const Eigen::VectorXd x = env->reset(0);
    EXPECT_EQ(x.size(), task.state_dim);
    EXPECT_TRUE(x.allFinite());
    const StepResult r = env->step(Eigen::VectorXd::Zero(task.action_dim));
    EXPECT_EQ(r.observation.size(), task.state_dim);
    EXPECT_TRUE(std::isfinite(r.reward));
  }
}

TEST(Registry, SameSeedSameEpisodeForEveryTask) {
  for (const Expected& task : kPaperTasks) {
    SCOPED_TRACE(task.name);
    auto a = make_env(task.name);
    auto b = make_env(task.name);
    EXPECT_EQ(a->reset(21), b->reset(21));
    const Eigen::VectorXd u = 0.3 * a->action_space().high;
    for (int i = 0; i < 5; ++i) {
      const StepResult ra = a->step(u);
      const StepResult rb = b->step(u);
      EXPECT_EQ(ra.observation, rb.observation);
      EXPECT_EQ(ra.reward, rb.reward);
    }
  }
}

TEST(Registry, AliasesAndListAgree) {
  EXPECT_EQ(make_env("MountainCarContinuous-v0")->name(), "mountain-car");
  EXPECT_EQ(make_env("InvertedPendulum-v2")->name(), "inverted-pendulum");
  EXPECT_EQ(make_env("LinearCars")->name(), "safe-cars");
  EXPECT_EQ(make_env("Pendulum-v0")->name(), "Pendulum-v0");
  EXPECT_EQ(make_env("InvertedDoublePendulum-v2")->observation_space().dim(), 11);
  std::set<std::string> names;
  for (const TaskInfo& info : task_list()) {
    EXPECT_FALSE(info.description.empty()) << info.name;
    EXPECT_TRUE(names.insert(info.name).second) << "duplicate " << info.name;
    for (const std::string& alias : info.aliases) {
      EXPECT_TRUE(names.insert(alias).second) << "duplicate " << alias;
    }
  }
  for (const Expected& task : kPaperTasks) EXPECT_TRUE(names.count(task.name)) << task.name;
}

TEST(Registry, ErrorsNameTheProblem) {
  try {
    make_env("cartpole");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown environment 'cartpole'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("mountain-car"), std::string::npos);
  }
  EnvOptions typo;
  typo.params["exploraton"] = "reference";
  EXPECT_THROW(make_env("bas", typo), std::invalid_argument);
  EnvOptions bad_value;
  bad_value.params["exploration"] = "wide";
  EXPECT_THROW(make_env("bas", bad_value), std::invalid_argument);
  EXPECT_THROW(make_env("swimmer", typo), std::invalid_argument);
}

TEST(Registry, OptionsApply) {
  EnvOptions reference;
  reference.params["exploration"] = "reference";
  EXPECT_EQ(make_env("bas", reference)->action_space().high[0], 10.0);
  EXPECT_EQ(make_env("bas")->action_space().high[0], 1.0);
  EnvOptions limited;
  limited.max_episode_steps = 2;
  auto env = make_env("safe-cars", limited);
  env->reset(0);
  EXPECT_FALSE(env->step(Eigen::VectorXd::Zero(1)).truncated);
  EXPECT_TRUE(env->step(Eigen::VectorXd::Zero(1)).truncated);
}

}  // namespace
}  // namespace safepilco::envs
