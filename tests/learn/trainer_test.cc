// Loop mechanics: block/relax branches end to end, resume, determinism, bad input. Small
// settings (linear controller, short horizon) keep these fast; learning itself is tested on the
// shipped task files (tests/cli/shipped_tasks_test.cc).
#include "safepilco/learn/trainer.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>

#include "safepilco/learn/initial_risk.h"
#include "safepilco/learn/json.h"
#include "trainer_support.h"

namespace safepilco::learn {
namespace {

using testing::CountingEnv;
using testing::literal;
using testing::make_set;

TaskConfig small_cars_task() {
  TaskConfig t = testing::safe_cars_task();
  t.J = 2;
  t.N = 3;
  t.horizon = 10;
  t.rollout_length = 10;
  t.controller = ControllerKind::kLinear;
  t.policy_maxiter = 5;
  t.policy_restarts = 1;
  t.model_restarts = 0;
  t.model_maxiter = 50;
  t.eval_runs = 1;
  t.xi0 = 2.0;
  return t;
}

CountingEnv cars() { return CountingEnv(envs::make_env("safe-cars")); }

// A safe set the initial state already violates (x2 >= 100): no policy can help, so the run
// stops after the random rollouts, before the first model fit, naming the literal.
TEST(Trainer, InfeasibleInitialStateStopsBeforeTheFirstModelFit) {
  TaskConfig t = small_cars_task();
  t.constraints = make_set({{literal(2, Relation::kAtLeast, 100.0f, 0)}});
  CountingEnv env = cars();
  std::set<Phase> seen;
  RunOptions options;
  options.hooks.on_progress = [&](const Progress& p) { seen.insert(p.phase); };
  try {
    train(t, env, options);
    FAIL() << "an infeasible task ran";
  } catch (const InfeasibleInitialState& e) {
    EXPECT_EQ(e.distribution(), 0u);
    EXPECT_GT(e.risk().risk, 0.99);
    EXPECT_EQ(e.risk().worst_clause, 0);
    EXPECT_EQ(e.risk().worst_literal, 0);
    EXPECT_DOUBLE_EQ(e.epsilon(), t.epsilon);
    EXPECT_NE(std::string(e.what()).find("clause 0 literal 0 fails with probability 1"), std::string::npos) << e.what();
  }
  EXPECT_EQ(env.resets, t.J);
  EXPECT_EQ(seen.count(Phase::kModelFit), 0u);
  t.mode = Mode::kPilco;  // nothing blocks in PILCO mode: no check
  CountingEnv pilco = cars();
  EXPECT_NO_THROW(train(t, pilco, {}));
}

// Car 2 drives at 0.5 m per step whatever the policy does: from x2 = -5 it passes x2 = -2 within
// the 10-step horizon, but the reset's tight spread starts far inside the set. Risk ~ 1 from the
// model's prediction, so every episode is blocked.
TaskConfig unavoidable_violation_task() {
  TaskConfig t = small_cars_task();
  t.m_init = Eigen::Vector4d(-6.0, 1.0, -5.0, 1.0);
  t.S_init = 0.03 * 0.03 * Eigen::Matrix4d::Identity();
  t.constraints = make_set({{literal(2, Relation::kAtMost, 0, -2.0f)}});
  return t;
}

TEST(Trainer, UnavoidableViolationBlocksEveryEpisodeAndRaisesXi) {
  const TaskConfig t = unavoidable_violation_task();
  CountingEnv env = cars();
  const RunResult r = train(t, env, {});
  EXPECT_EQ(env.resets, t.J);  // only the random rollouts touched the system
  EXPECT_EQ(r.state.blocked_episodes, t.N);
  ASSERT_EQ(r.state.log.size(), 3u);
  double xi = t.xi0;
  for (const IterationLog& l : r.state.log) {
    EXPECT_EQ(l.verdict, IterationVerdict::kBlocked);
    EXPECT_FALSE(l.rollout.has_value());
    EXPECT_DOUBLE_EQ(l.xi, xi);
    xi *= 1.5;
    EXPECT_DOUBLE_EQ(l.next_xi, xi);
    EXPECT_GT(l.predicted_risk, 0.99);
  }
  EXPECT_FALSE(r.policy_was_executed);
  EXPECT_FALSE(r.state.log[1].model.refitted);  // no new data, no refit
}

// A safe set far from anything reachable: risk ~ 0, every episode runs and relaxes xi.
TEST(Trainer, TrivialConstraintRunsEveryEpisodeAndRelaxesXi) {
  TaskConfig t = small_cars_task();
  t.constraints = make_set({{literal(0, Relation::kAtMost, 0, 1000.0f)}});
  CountingEnv env = cars();
  const RunResult r = train(t, env, {});
  EXPECT_EQ(env.resets, t.J + t.N * (1 + t.eval_runs));
  EXPECT_EQ(r.state.blocked_episodes, 0);
  double xi = t.xi0;
  for (const IterationLog& l : r.state.log) {
    EXPECT_EQ(l.verdict, IterationVerdict::kAcceptedRelaxed);
    ASSERT_TRUE(l.rollout.has_value());
    EXPECT_EQ(l.rollout->steps, t.rollout_length);
    EXPECT_DOUBLE_EQ(l.xi, xi);
    xi *= 0.75;
    EXPECT_TRUE(l.model.refitted);
    EXPECT_EQ(l.evaluations.size(), 1u);
  }
  EXPECT_TRUE(r.policy_was_executed);
  EXPECT_EQ(r.state.data.size(), t.J * 10 + t.N * 10);
}

// The prediction the last executed policy was judged by, next to its episode, in raw coordinates.
TEST(Trainer, RecordsThePlannedRolloutOfTheLastExecutedPolicy) {
  TaskConfig t = small_cars_task();
  t.N = 2;
  t.m_init = Eigen::Vector4d(-6.0, 1.0, -5.0, 1.0);
  t.S_init = 0.03 * 0.03 * Eigen::Matrix4d::Identity();
  t.constraints = make_set({{literal(0, Relation::kAtMost, 0, 1000.0f)}});
  CountingEnv env = cars();
  const RunResult r = train(t, env, {});
  ASSERT_TRUE(r.state.planned_rollout.has_value());
  const PlannedRollout& p = *r.state.planned_rollout;
  EXPECT_EQ(p.iteration, 2);
  ASSERT_EQ(p.mean.rows(), t.horizon + 1);
  ASSERT_EQ(p.variance.rows(), t.horizon + 1);
  ASSERT_EQ(p.executed.rows(), t.rollout_length + 1);
  EXPECT_EQ(p.mean.cols(), 4);
  EXPECT_TRUE(p.mean.row(0).transpose().isApprox(t.m_init, 1e-12));  // x_0 ~ N(m_init, S_init), undone normalisation
  EXPECT_TRUE(p.variance.row(0).transpose().isApprox(t.S_init.diagonal(), 1e-9));
  EXPECT_LT((p.executed.row(0).transpose() - t.m_init).cwiseAbs().maxCoeff(), 0.2);  // the reset: 0.03 spread
  EXPECT_NEAR(p.executed(10, 2), -5.0 + 10 * 0.5, 0.2);                              // car 2 drives 0.5 m per step
  EXPECT_NEAR(p.mean(10, 2), p.executed(10, 2), 0.5);                                // and the model knows it
  const TrainingState back = training_state_from_json(nlohmann::json::parse(to_json(r.state).dump()));
  ASSERT_TRUE(back.planned_rollout.has_value());
  EXPECT_EQ(back.planned_rollout->executed, p.executed);
  EXPECT_EQ(back.planned_rollout->variance, p.variance);
}

// With a negligible safety weight the optimum drives through the junction (risk near 1); the
// search also evaluated certified policies (its start brakes early enough), and the best of
// those runs instead of a blocked episode.
TEST(Trainer, UncertifiedOptimumFallsBackToTheBestCertifiedPolicyEvaluated) {
  TaskConfig task = small_cars_task();
  task.xi0 = 1e-6;
  task.xi_decrease = 1.0;
  CountingEnv env = cars();
  const RunResult r = train(task, env, {});
  int fallbacks = 0;
  for (const IterationLog& log : r.state.log) {
    if (!log.policy.certified_fallback) continue;
    ++fallbacks;
    EXPECT_NE(log.verdict, IterationVerdict::kBlocked) << "iteration " << log.iteration;
    EXPECT_LT(log.predicted_risk, task.epsilon) << "iteration " << log.iteration;
  }
  EXPECT_GT(fallbacks, 0) << "no optimum was uncertified: the test exercises nothing";
  EXPECT_EQ(r.state.violation_steps, 0);
}

// As many policy runs as threads are optimised at the same time, each on its own copy of the
// objective; the run is the one of optimising them in turn, the certified fallback included.
TEST(Trainer, ConcurrentPolicyRunsGiveTheRunOfRunsInTurn) {
  TaskConfig task = small_cars_task();
  task.xi0 = 1e-6;  // fallbacks happen (the test above)
  task.xi_decrease = 1.0;
  task.policy_restarts = 2;
  const int threads_before = omp_get_max_threads();
  const auto run_on = [&](int threads) {
    omp_set_num_threads(threads);
    CountingEnv env = cars();
    return train(task, env, {});
  };
  const RunResult in_turn = run_on(1), concurrent = run_on(2);
  omp_set_num_threads(threads_before);
  ASSERT_EQ(concurrent.state.log.size(), in_turn.state.log.size());
  int fallbacks = 0;
  for (std::size_t i = 0; i < in_turn.state.log.size(); ++i) {
    const IterationLog &a = in_turn.state.log[i], &b = concurrent.state.log[i];
    EXPECT_EQ(b.policy.evaluations, a.policy.evaluations) << "iteration " << i;
    EXPECT_EQ(b.policy.best_run, a.policy.best_run) << "iteration " << i;
    EXPECT_EQ(b.policy.best_objective, a.policy.best_objective) << "iteration " << i;
    EXPECT_EQ(b.policy.certified_fallback, a.policy.certified_fallback) << "iteration " << i;
    EXPECT_EQ(b.predicted_return, a.predicted_return) << "iteration " << i;
    EXPECT_EQ(b.predicted_risk, a.predicted_risk) << "iteration " << i;
    EXPECT_EQ(b.verdict, a.verdict) << "iteration " << i;
    fallbacks += a.policy.certified_fallback;
  }
  EXPECT_EQ(concurrent.state.policy_params, in_turn.state.policy_params);
  EXPECT_EQ(concurrent.state.data.inputs(), in_turn.state.data.inputs());
  EXPECT_GT(fallbacks, 0) << "no fallback: the certified policies' merge is not exercised";
}

TEST(Trainer, PlainPilcoAlwaysExecutes) {
  TaskConfig t = small_cars_task();
  t.mode = Mode::kPilco;
  t.N = 2;
  t.data_kept_per_rollout = 4;
  CountingEnv env = cars();
  const RunResult r = train(t, env, {});
  for (const IterationLog& l : r.state.log) EXPECT_EQ(l.verdict, IterationVerdict::kExecuted);
  EXPECT_EQ(r.state.data.size(), t.J * 10 + t.N * 4);  // only the first 4 of each policy rollout
  EXPECT_EQ(r.state.blocked_episodes, 0);
}

// A whole run with every checkpoint it wrote (after the random rollouts and after each
// iteration), and a run resumed from one of them through JSON, as the CLI's --resume does.
struct CheckpointedRun {
  RunResult result;
  std::vector<TrainingState> checkpoints;
};

CheckpointedRun run_with_checkpoints(const TaskConfig& t, std::uint64_t seed) {
  CheckpointedRun run;
  RunOptions options;
  options.seed = seed;
  options.hooks.on_checkpoint = [&](const TrainingState& s) { run.checkpoints.push_back(s); };
  CountingEnv env = cars();
  run.result = train(t, env, options);
  return run;
}

RunResult resume_from(const TaskConfig& t, const TrainingState& checkpoint, std::uint64_t seed, CountingEnv& env) {
  const TrainingState restored = training_state_from_json(nlohmann::json::parse(to_json(checkpoint).dump()));
  EXPECT_EQ(restored.policy_params, checkpoint.policy_params);
  RunOptions resume;
  resume.seed = seed;
  resume.resume = &restored;
  return train(t, env, resume);
}

TEST(Trainer, SameSeedSameRunAndResumeContinuesExactly) {
  TaskConfig t = small_cars_task();
  t.mode = Mode::kPilco;
  t.N = 2;
  const CheckpointedRun run = run_with_checkpoints(t, 42);
  const RunResult& full = run.result;
  ASSERT_EQ(run.checkpoints.size(), 3u);

  CountingEnv env2 = cars();
  RunOptions again;
  again.seed = 42;
  const RunResult repeat = train(t, env2, again);
  EXPECT_EQ(repeat.state.policy_params, full.state.policy_params);

  CountingEnv env3 = cars();
  const RunResult resumed = resume_from(t, run.checkpoints[1], 42, env3);
  EXPECT_EQ(env3.resets, 1 + t.eval_runs);  // only iteration 2 ran
  EXPECT_EQ(resumed.state.policy_params, full.state.policy_params);
  EXPECT_EQ(resumed.state.log.size(), 2u);
  EXPECT_EQ(resumed.state.log[1].rollout->return_full, full.state.log[1].rollout->return_full);

  CountingEnv env4 = cars();
  EXPECT_THROW(resume_from(t, run.checkpoints[1], 7, env4), std::invalid_argument);
}

// policy_optimiser.start = "best": every policy that ran is kept (and checkpointed); each search
// starts from the best of them and the last policy under its iteration's model, logs that J and
// never ends below it; a run resumed from a checkpoint continues with the same bytes.
TEST(Trainer, BestStartKeepsTheExecutedPoliciesAndStartsFromTheBest) {
  TaskConfig t = small_cars_task();
  t.mode = Mode::kPilco;
  t.N = 4;
  t.policy_start = PolicyStart::kBestExecuted;
  const CheckpointedRun run = run_with_checkpoints(t, 5);
  const TrainingState& s = run.result.state;
  ASSERT_EQ(s.executed_params.size(), 4u);
  ASSERT_EQ(run.checkpoints.size(), 5u);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(s.executed_params[k], run.checkpoints[k + 1].accepted_params) << k;
  for (const IterationLog& l : s.log) {
    EXPECT_TRUE(std::isfinite(l.policy.start_objective)) << l.iteration;
    EXPECT_LT(l.policy.start, l.iteration - 1) << "only policies that ran before";
    EXPECT_GE(l.policy.best_objective, l.policy.start_objective) << l.iteration;
  }
  EXPECT_EQ(s.log[0].policy.start, -1);
  CountingEnv env = cars();
  const RunResult resumed = resume_from(t, run.checkpoints[2], 5, env);
  EXPECT_EQ(resumed.state.policy_params, s.policy_params);
  ASSERT_EQ(resumed.state.executed_params.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(resumed.state.executed_params[k], s.executed_params[k]) << k;
  EXPECT_EQ(resumed.state.log[3].policy.start, s.log[3].policy.start);

  // The last policy made bad (all parameters 0: no action) in a checkpoint: the next search
  // starts from an executed policy instead, and with "last" from the bad one.
  TrainingState bad = run.checkpoints[2];
  bad.policy_params.setZero();
  for (PolicyStart start : {PolicyStart::kBestExecuted, PolicyStart::kLast}) {
    t.policy_start = start;
    CountingEnv env2 = cars();
    const RunResult r = resume_from(t, bad, 5, env2);
    if (start == PolicyStart::kBestExecuted) {
      EXPECT_GE(r.state.log[2].policy.start, 0);
    } else {
      EXPECT_EQ(r.state.log[2].policy.start, -1);
    }
  }
}

TEST(Trainer, LastStartIsTheReferencesAndLogsNoStartObjective) {
  TaskConfig t = small_cars_task();
  t.mode = Mode::kPilco;
  t.N = 2;
  CountingEnv env = cars();
  const RunResult r = train(t, env, {});
  EXPECT_EQ(r.state.executed_params.size(), 2u);
  for (const IterationLog& l : r.state.log) {
    EXPECT_EQ(l.policy.start, -1);
    EXPECT_TRUE(std::isnan(l.policy.start_objective));
  }
}

// Timings aside, the bytes of a state's JSON (what the checkpoint and run.json hold).
void erase_timings(nlohmann::json& j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      const std::string key = it.key();
      if (key.size() >= 7 && key.compare(key.size() - 7, 7, "seconds") == 0) {
        it = j.erase(it);
      } else {
        erase_timings(it.value());
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (auto& v : j) erase_timings(v);
  }
}

std::string without_timings(const TrainingState& state) {
  nlohmann::json j = to_json(state);
  erase_timings(j);
  return j.dump();
}

// A blocked iteration adds no data, so the next one reuses the model without a refit; a run
// resumed there rebuilds that model from the checkpoint's hyperparameters (core's
// full_gp_posterior, the fit's own factorisation), and must continue with the same bytes.
TEST(Trainer, ResumeAfterABlockedIterationContinuesExactly) {
  TaskConfig t = unavoidable_violation_task();  // every episode blocked
  t.N = 2;
  const CheckpointedRun run = run_with_checkpoints(t, 5);
  const RunResult& full = run.result;
  ASSERT_EQ(run.checkpoints.size(), 3u);
  ASSERT_EQ(full.state.log[0].verdict, IterationVerdict::kBlocked);
  ASSERT_FALSE(full.state.log[1].model.refitted);  // iteration 2 used iteration 1's model

  CountingEnv env2 = cars();
  const RunResult resumed = resume_from(t, run.checkpoints[1], 5, env2);
  EXPECT_EQ(resumed.state.policy_params, full.state.policy_params);
  EXPECT_EQ(resumed.state.log[1].predicted_risk, full.state.log[1].predicted_risk);
  const std::string a = without_timings(resumed.state), b = without_timings(full.state);
  const std::size_t at =
      static_cast<std::size_t>(std::mismatch(a.begin(), a.end(), b.begin(), b.end()).first - a.begin());
  const std::size_t from = at < 60 ? 0 : at - 60;
  EXPECT_TRUE(a == b) << "the states differ at byte " << at << ":\n  resumed: ..." << a.substr(from, 120)
                      << "\n  full:    ..." << b.substr(from, 120);
}

TEST(Trainer, ProgressReportsEveryPhase) {
  TaskConfig t = small_cars_task();
  t.N = 1;
  std::set<Phase> seen;
  RunOptions options;
  options.hooks.on_progress = [&](const Progress& p) { seen.insert(p.phase); };
  CountingEnv env = cars();
  train(t, env, options);
  for (Phase p :
       {Phase::kRandomRollouts, Phase::kModelFit, Phase::kPolicyOptimisation, Phase::kSafetyCheck, Phase::kDone})
    EXPECT_TRUE(seen.count(p)) << to_string(p);
}

TEST(Trainer, RejectsInconsistentTasks) {
  CountingEnv env = cars();
  auto expect_rejected = [&](TaskConfig t, const std::string& field) {
    try {
      train(t, env, {});
      ADD_FAILURE() << "accepted a task with a bad " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  TaskConfig t = small_cars_task();
  t.J = 0;
  expect_rejected(t, "J");
  t = small_cars_task();
  t.max_action = Eigen::Vector2d(0.2, 0.2);
  expect_rejected(t, "max_action");
  t = small_cars_task();
  t.S_init = -Eigen::Matrix4d::Identity();
  expect_rejected(t, "S_init");
  t = small_cars_task();
  t.constraints.count = 0;
  expect_rejected(t, "constraints");
  t = small_cars_task();
  t.reward.weights = Eigen::Vector2d(1.0, 0.0);
  expect_rejected(t, "reward");
  t = small_cars_task();
  t.rollout_length = t.horizon + 1;  // one step past what the safety check certifies
  expect_rejected(t, "rollout length");
  t.mode = Mode::kPilco;  // plain PILCO certifies nothing: longer rollouts are allowed
  EXPECT_NO_THROW(validate_task(t, 4, 1));
  EXPECT_EQ(env.resets, 0);  // nothing ran
}

TEST(Trainer, CheckpointErrorsNameTheKey) {
  nlohmann::json j = nlohmann::json::parse(R"({"format": "safepilco-checkpoint-1", "task_name": "x"})");
  try {
    training_state_from_json(j);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("seed"), std::string::npos) << e.what();
  }
  EXPECT_THROW(training_state_from_json(nlohmann::json::parse(R"({"format": "other"})")), std::invalid_argument);
  // A malformed policy history names its key too.
  TaskConfig t = small_cars_task();
  t.mode = Mode::kPilco;
  t.N = 1;
  CountingEnv env = cars();
  nlohmann::json good = to_json(train(t, env, {}).state);
  good["executed_params"] = nlohmann::json::parse(R"([[1.0, "x"]])");
  try {
    training_state_from_json(good);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint: key 'executed_params'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace safepilco::learn
