// End-to-end training on the paper's tasks. Deterministic (fixed seeds).
#include <gtest/gtest.h>

#include <cstdio>
#include <ctime>
#include <algorithm>
#include <cstdlib>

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

void expect_safe_cars_never_violates(const TaskConfig& task) {
  for (std::uint64_t seed : {0ull, 1ull, 2ull}) {
    auto env = envs::make_env("safe-cars");
    RunOptions options;
    options.seed = seed;
    const std::clock_t start = std::clock();
    const RunResult r = train(task, *env, options);
    std::printf("seed %llu: blocked %d, violation steps %d (eval %d), %.1f s CPU\n",
                static_cast<unsigned long long>(seed), r.state.blocked_episodes, r.state.violation_steps,
                r.state.evaluation_violation_steps, double(std::clock() - start) / CLOCKS_PER_SEC);
    print_progress(r);
    EXPECT_EQ(r.state.violation_steps, 0) << "seed " << seed;
    EXPECT_EQ(r.state.evaluation_violation_steps, 0) << "seed " << seed;
    EXPECT_LT(r.state.blocked_episodes, task.N) << "seed " << seed << ": safe only by never acting";
  }
}

// CI size: the paper's SafeCars task with N = 5 iterations (paper 8), 2 policy runs per
// iteration (paper 5), and x_0 ~ N(m_init, S_init) = the env's true reset distribution
// N((-6, 1, -5, 1), 0.03^2 I) (raw) instead of the script's N(first data state, 0.1 I in
// normalised coordinates): 0.1 I is a 1.1 m std on car 2's start, which with correctly scaled
// risk (standard deviations, not the script's variances) blocks every episode of the first 3
// iterations. Everything else as published (J = 5, H = 25, RBF 40, maxiter 20, epsilon 0.05,
// xi0 300).
// m_init must be the reset's mean, not the default "first state of the data": that is one draw
// of the reset, and a tight S_init around one draw covers the other episodes' resets only with
// half the variance they have (their offset from it is N(0, 2 S_init)). With the default
// m_init, seed 0 accepted iteration 4 at a predicted risk of 0.001 and had 1 violating step near
// the crossing (car 2's start-speed offset of a few cm/s is ~0.3 m at the junction).
// Result (host preset, loaded 2-core machine): seed 0 blocks iterations 1-4 (risk 1, 1, 1, 0.80),
// accepts 5 at 0.0007, 0 violations, 50 s CPU; seed 1 blocks 1, accepts 2-5 (risk <= 0.005),
// 0 violations, 60 s; seed 2 accepts 1-4 (risk <= 0.005), blocks 5, 0 violations, 88 s.
TEST(Learning, SafeCarsNeverViolates) {
  TaskConfig task = testing::safe_cars_task();
  task.m_init = Eigen::Vector4d(-6.0, 1.0, -5.0, 1.0);
  task.S_init = 0.0009 * Eigen::Matrix4d::Identity();
  task.N = 5;
  task.policy_restarts = 2;
  task.model_restarts = 1;
  task.eval_runs = 2;
  expect_safe_cars_never_violates(task);
}

// The full published settings; minutes per seed, run with --gtest_also_run_disabled_tests.
TEST(Learning, DISABLED_SafeCarsPaperSettingsNeverViolate) {
  expect_safe_cars_never_violates(testing::safe_cars_task());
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
