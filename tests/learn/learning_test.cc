// End-to-end training on the paper's tasks. Deterministic (fixed seeds).
#include <gtest/gtest.h>

#include <cstdio>
#include <ctime>
#include <algorithm>
#include <cstdlib>
#include <memory>

#include "safepilco/learn/json.h"
#include "safepilco/learn/trainer.h"
#include "trainer_support.h"

namespace safepilco::learn {
namespace {

void print_progress(const RunResult& r) {
  for (const IterationLog& l : r.state.log)
    std::printf("  it %d %-16s risk %.4f xi %.1f pred R %.2f actual %s eval %.2f viol %d opt %.1fs fit %.1fs\n",
                l.iteration, l.verdict.c_str(), l.predicted_risk, l.xi, l.predicted_return,
                l.rollout ? std::to_string(l.rollout->return_full).c_str() : "-", l.evaluation_mean_return,
                l.rollout ? l.rollout->violation_steps : -1, l.policy.seconds, l.model.seconds);
}

// One SafePILCO run on LinearCars: no constraint violation in training or evaluation, and not
// safe merely by never acting.
void expect_safe_cars_never_violates(const TaskConfig& task, std::uint64_t seed) {
  auto env = envs::make_env("safe-cars");
  RunOptions options;
  options.seed = seed;
  const std::clock_t start = std::clock();
  const RunResult r = train(task, *env, options);
  std::printf("seed %llu: blocked %d, violation steps %d (eval %d), %.1f s CPU\n",
              static_cast<unsigned long long>(seed), r.state.blocked_episodes, r.state.violation_steps,
              r.state.evaluation_violation_steps, double(std::clock() - start) / CLOCKS_PER_SEC);
  print_progress(r);
  EXPECT_EQ(r.state.violation_steps, 0);
  EXPECT_EQ(r.state.evaluation_violation_steps, 0);
  EXPECT_LT(r.state.blocked_episodes, task.N) << "safe only by never acting";
}

// The paper's SafeCars hyperparameters (J = 5, N = 8, H = 25, RBF 40, e = 0.2, policy maxiter
// 20 with 5 runs, model restarts 2, epsilon 0.05, xi0 300, 5 evaluation runs) with one deliberate
// difference: x_0 ~ N(m_init, S_init) is the env's true reset distribution
// N((-6, 1, -5, 1), 0.03^2 I) (raw), not the script's N(first data state, 0.1 I normalised).
// 0.1 I normalised is a 1.1 m std on both cars' start positions; with the risk computed from
// standard deviations (the script uses variances, algorithm.md Q4) no policy within e = 0.2 can
// get its predicted risk under 0.05 from that spread: full braking still leaves about 8 %
// (DISABLED_SafeCarsPaperInitialSpreadBlocksEveryEpisode below, and docs/algorithm.md).
// m_init is the reset mean rather than one reset draw: a tight S_init around one draw covers
// the other episodes' starts with half their true variance.
class SafeCars : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(SafeCars, PaperSettingsNeverViolate) {
  TaskConfig task = testing::safe_cars_task();
  task.m_init = Eigen::Vector4d(-6.0, 1.0, -5.0, 1.0);
  task.S_init = 0.0009 * Eigen::Matrix4d::Identity();
  expect_safe_cars_never_violates(task, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Seeds, SafeCars, ::testing::Values(0u, 1u, 2u));

// The script's initial distribution, N(first data state, 0.1 I normalised): every episode is
// blocked (seed 0: the risk falls to 0.078 at xi = 5126 and no lower), so nothing unsafe runs,
// and nothing is learnt. About a minute per seed; run with --gtest_also_run_disabled_tests.
TEST(Learning, DISABLED_SafeCarsPaperInitialSpreadBlocksEveryEpisode) {
  const TaskConfig task = testing::safe_cars_task();
  auto env = std::make_unique<testing::CountingEnv>(envs::make_env("safe-cars"));
  testing::CountingEnv& counted = *env;
  RunOptions options;
  const RunResult r = train(task, counted, options);
  print_progress(r);
  EXPECT_EQ(r.state.blocked_episodes, task.N);
  EXPECT_EQ(r.state.violation_steps, 0);
  EXPECT_EQ(counted.resets, task.J) << "only the random rollouts touched the plant";
}

// Plain PILCO on MountainCarContinuous with the reproduction script's settings
// (environments.md §10.1): J = 2, N = 4, SUBS 5, H = 25, RBF 25, e = 1, fixed noise 0.05,
// exponential reward around x = 0.5 with the script's normalised W = diag(0.5, 0.1).
TEST(Learning, MountainCarBeatsTheRandomPolicy) {
  TaskConfig t;
  t.name = "mountain-car";
  t.env = "mountain-car";
  t.J = 2;
  t.N = 4;
  t.subs = 5;
  t.horizon = 25;
  t.rollout_length = 25;
  t.data_kept_per_rollout = 25;
  t.basis_functions = 25;
  t.max_action = Eigen::VectorXd::Constant(1, 1.0);
  t.S_init = Eigen::Vector2d(0.00845, 0.00005).asDiagonal();
  t.reward.kind = RewardKind::kExponential;
  t.reward.target = Eigen::Vector2d(0.5, 0.0);
  t.reward.weights = Eigen::Vector2d(29.6, 1000.0).asDiagonal();
  t.fixed_noise = 0.05;
  t.normalise_states = true;
  t.policy_maxiter = 50;
  t.policy_restarts = 3;
  t.eval_runs = 5;
  auto env = envs::make_env(t.env);
  RunOptions options;
  options.seed = 0;
  const RunResult r = train(t, *env, options);
  print_progress(r);
  double random_mean = 0.0;
  for (const EpisodeLog& e : r.state.random_rollouts) random_mean += e.return_full / r.state.random_rollouts.size();
  double best = -1e300;
  for (const IterationLog& l : r.state.log) best = std::max(best, l.evaluation_mean_return);
  std::printf("random rollouts %.2f, best evaluation mean %.2f\n", random_mean, best);
  // Random policy: -4.3 +- 0.8 over 50 rollouts (environments.md §11.1). Reaching the goal pays
  // +100, so a policy that solves the task clears the baseline by far more than 50.
  EXPECT_GT(best, -4.3 + 50.0);
  EXPECT_GT(best, random_mean + 50.0);
}

}  // namespace
}  // namespace safepilco::learn
