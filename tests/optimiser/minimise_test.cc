// The one optimiser layer: convergence, restarts, failure containment, limits, budget and
// concurrent runs.
#include "safepilco/optimiser/minimise.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace safepilco::optimiser {
namespace {

double rosenbrock(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
  const double a = 1.0 - x(0), b = x(1) - x(0) * x(0);
  g(0) = -2.0 * a - 400.0 * x(0) * b;
  g(1) = 200.0 * b;
  return a * a + 100.0 * b * b;
}

// Minimises `loss` (Rosenbrock behind a wrapper) from the classic start (-1.2, 1), where the loss
// is 24.2, every restart from `restart`.
Result from_the_classic_start(const LossFunction& loss, const Options& options, const Eigen::Vector2d& restart) {
  return minimise(
      loss, Eigen::Vector2d(-1.2, 1.0), [restart](int) { return Eigen::VectorXd(restart); }, options);
}

// Rosenbrock after a pause: an evaluation that takes wall time whatever the machine's load.
double slow_rosenbrock(const Eigen::VectorXd& x, Eigen::VectorXd& g, std::chrono::microseconds pause) {
  std::this_thread::sleep_for(pause);
  return rosenbrock(x, g);
}

// Each run with its own loss from the classic start, every restart from (0.5, 0.5).
Result from_the_classic_start(const LossFactory& make_loss, const Options& options,
                              const std::function<void(const Progress&)>& on_evaluation) {
  return minimise(
      make_loss, Eigen::Vector2d(-1.2, 1.0), [](int) { return Eigen::VectorXd(Eigen::Vector2d(0.5, 0.5)); }, options,
      on_evaluation);
}

TEST(Minimise, ConvergesOnRosenbrock) {
  Options options;
  options.max_iterations = 200;
  const Result r = minimise(rosenbrock, Eigen::Vector2d(-1.2, 1.0), {}, options);
  EXPECT_NEAR(r.x(0), 1.0, 1e-4);
  EXPECT_NEAR(r.x(1), 1.0, 1e-4);
  ASSERT_EQ(r.runs.size(), 1u) << r.runs[0].stop_reason;
  EXPECT_EQ(r.runs[0].stop_reason, "converged") << r.runs[0].iterations;
  EXPECT_EQ(r.runs[0].failed_evaluations, 0);
}

// Two basins: x = -1 (loss 1) and x = +2 (loss 0). Run 0 starts in the worse one.
double two_basins(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
  const double a = (x(0) + 1.0) * (x(0) + 1.0) + 1.0, b = (x(0) - 2.0) * (x(0) - 2.0);
  if (a < b) {
    g(0) = 2.0 * (x(0) + 1.0);
    return a;
  }
  g(0) = 2.0 * (x(0) - 2.0);
  return b;
}

TEST(Minimise, RestartsKeepTheBestRun) {
  Options options;
  options.runs = 3;
  const auto restart = [](int run) { return Eigen::VectorXd::Constant(1, run == 1 ? 3.0 : -3.0); };
  const Result r = minimise(two_basins, Eigen::VectorXd::Constant(1, -1.5), restart, options);
  EXPECT_NEAR(r.x(0), 2.0, 1e-6);
  EXPECT_EQ(r.best_run, 1);
  EXPECT_EQ(r.runs.size(), 3u);
  EXPECT_NEAR(r.runs[2].best_loss, 1.0, 1e-8);  // the last run ended worse; it was not kept
}

TEST(Minimise, FailedEvaluationsAreContained) {
  // Throws (like a Cholesky failure) for x > 0.5 and returns NaN for x < -3: the minimum of
  // (x - 1)^2 on the feasible side is at the boundary.
  const LossFunction loss = [](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    if (x(0) > 0.5) throw std::runtime_error("cholesky failed");
    if (x(0) < -3.0) return std::nan("");
    g(0) = 2.0 * (x(0) - 1.0);
    return (x(0) - 1.0) * (x(0) - 1.0);
  };
  Options options;
  options.max_iterations = 100;
  const Result r = minimise(loss, Eigen::VectorXd::Constant(1, -2.0), {}, options);
  EXPECT_GT(r.runs[0].failed_evaluations, 0);
  EXPECT_FALSE(r.failures.empty());
  EXPECT_LE(r.x(0), 0.5);
  EXPECT_GT(r.x(0), 0.0);
  EXPECT_TRUE(std::isfinite(r.loss));
}

TEST(Minimise, AllFailingKeepsTheStart) {
  const LossFunction loss = [](const Eigen::VectorXd&, Eigen::VectorXd&) -> double {
    throw std::runtime_error("always");
  };
  const Result r = minimise(loss, Eigen::VectorXd::Constant(2, 0.25), {}, {});
  EXPECT_TRUE(r.x.isApprox(Eigen::VectorXd::Constant(2, 0.25)));
  EXPECT_FALSE(std::isfinite(r.loss));
}

TEST(Minimise, TimeBudgetStopsEarlyWithTheBestPoint) {
  const LossFunction slow = [](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    return slow_rosenbrock(x, g, std::chrono::milliseconds(5));
  };
  Options options;
  options.max_iterations = 10000;
  options.runs = 5;
  options.time_budget_s = 0.05;
  const Result r = from_the_classic_start(slow, options, Eigen::Vector2d(0, 0));
  EXPECT_TRUE(r.budget_exhausted);
  EXPECT_LT(r.runs.size(), 5u);
  EXPECT_EQ(r.runs.back().stop_reason, "time_budget");
  EXPECT_LT(r.loss, 24.2);  // better than the start (loss 24.2)
}

TEST(Minimise, EvaluationLimitStopsTheRunWithTheBestPoint) {
  int calls = 0;
  const LossFunction counted = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    ++calls;
    return rosenbrock(x, g);
  };
  Options options;
  options.max_iterations = 1000;
  options.max_evaluations = 7;
  options.runs = 2;
  const Result r = from_the_classic_start(counted, options, Eigen::Vector2d(0.5, 0.5));
  ASSERT_EQ(r.runs.size(), 2u);
  for (const RunReport& run : r.runs) {
    EXPECT_EQ(run.evaluations, 7);
    EXPECT_EQ(run.stop_reason, "max_evaluations");
    EXPECT_FALSE(run.stopped_normally());
  }
  EXPECT_EQ(calls, 14);
  EXPECT_EQ(r.evaluations, 14);
  EXPECT_LT(r.loss, 24.2);
}

TEST(Minimise, ANonFiniteStartEndsOnlyItsRun) {
  // Run 0 starts where the loss is NaN: nothing to follow, so it stops after that evaluation;
  // run 1 starts at a finite point and converges.
  const LossFunction loss = [](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    if (x(0) > 10.0) return std::nan("");
    g(0) = 2.0 * (x(0) - 1.0);
    return (x(0) - 1.0) * (x(0) - 1.0);
  };
  Options options;
  options.runs = 2;
  const Result r = minimise(
      loss, Eigen::VectorXd::Constant(1, 20.0), [](int) { return Eigen::VectorXd::Constant(1, 3.0); }, options);
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_EQ(r.runs[0].stop_reason, "start_not_finite");
  EXPECT_EQ(r.runs[0].evaluations, 1);
  EXPECT_FALSE(std::isfinite(r.runs[0].best_loss));
  EXPECT_EQ(r.runs[1].stop_reason, "converged");
  EXPECT_EQ(r.best_run, 1);
  EXPECT_NEAR(r.x(0), 1.0, 1e-6);
}

// Run r minimises a shifted Rosenbrock (its own minimum) that fails for some points, with state
// of its own (an evaluation counter); runs 1 and 3 have the same loss and start, so they tie.
LossFunction run_loss(int run, std::vector<int>* calls) {
  return [run, calls](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    ++(*calls)[static_cast<std::size_t>(run)];
    if (run == 2 && x(0) > 0.9) throw std::runtime_error("cholesky failed");
    const double offset = run == 1 || run == 3 ? 0.25 : 1.0 + run;
    return rosenbrock(x, g) + offset;
  };
}

Result run_four(int concurrent, std::vector<int>* calls,
                const std::function<void(const Progress&)>& on_evaluation = {}) {
  Options options;
  options.max_iterations = 60;
  options.runs = 4;
  options.concurrent_runs = concurrent;
  calls->assign(4, 0);
  return minimise([calls](int run) { return run_loss(run, calls); }, Eigen::Vector2d(-1.2, 1.0),
                  [](int run) { return Eigen::VectorXd(Eigen::Vector2d(run == 2 ? 0.6 : 0.3, -0.5)); }, options,
                  on_evaluation);
}

TEST(Minimise, ConcurrentRunsGiveTheResultOfRunsInTurn) {
  std::vector<int> calls_in_turn, calls;
  const Result in_turn = run_four(1, &calls_in_turn);
  EXPECT_EQ(in_turn.best_run, 1) << "runs 1 and 3 tie: the earliest is kept";
  EXPECT_FALSE(in_turn.failures.empty());
  for (int concurrent : {2, 3, 4, 8}) {
    const Result r = run_four(concurrent, &calls);
    EXPECT_EQ(calls, calls_in_turn) << concurrent << ": every run made its own evaluations";
    EXPECT_EQ(r.x, in_turn.x) << concurrent;
    EXPECT_EQ(r.loss, in_turn.loss) << concurrent;
    EXPECT_EQ(r.best_run, in_turn.best_run) << concurrent;
    EXPECT_EQ(r.iterations, in_turn.iterations) << concurrent;
    EXPECT_EQ(r.evaluations, in_turn.evaluations) << concurrent;
    EXPECT_EQ(r.failures, in_turn.failures) << concurrent << ": in run order";
    ASSERT_EQ(r.runs.size(), in_turn.runs.size()) << concurrent;
    for (std::size_t i = 0; i < r.runs.size(); ++i) {
      EXPECT_EQ(r.runs[i].evaluations, in_turn.runs[i].evaluations) << concurrent << " run " << i;
      EXPECT_EQ(r.runs[i].best_loss, in_turn.runs[i].best_loss) << concurrent << " run " << i;
      EXPECT_EQ(r.runs[i].stop_reason, in_turn.runs[i].stop_reason) << concurrent << " run " << i;
    }
  }
}

TEST(Minimise, ConcurrentRunsOverlapAndReportOneAtATime) {
  // Each evaluation sleeps, so two runs on two threads overlap whatever the machine's load.
  std::atomic<int> in_flight{0}, most_in_flight{0}, in_hook{0};
  bool hook_reentered = false;
  const LossFactory make_loss = [&](int) -> LossFunction {
    return [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
      const int now = ++in_flight;
      int seen = most_in_flight;
      while (now > seen && !most_in_flight.compare_exchange_weak(seen, now)) {
      }
      const double value = slow_rosenbrock(x, g, std::chrono::milliseconds(2));
      --in_flight;
      return value;
    };
  };
  Options options;
  options.max_iterations = 5;
  options.runs = 2;
  options.concurrent_runs = 2;
  const Result r = from_the_classic_start(make_loss, options, [&](const Progress&) {
    if (++in_hook > 1) hook_reentered = true;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
    --in_hook;
  });
  EXPECT_EQ(most_in_flight.load(), 2) << "the two runs ran at the same time";
  EXPECT_FALSE(hook_reentered) << "the progress hook is called from one thread at a time";
  EXPECT_EQ(r.runs.size(), 2u);
}

#ifdef _OPENMP
TEST(Minimise, ARunLeftAloneGetsTheThreadsOfTheFinishedRuns) {
  // Run 1 converges at once (a quadratic from its minimum's neighbourhood); run 0 takes 1 ms per
  // evaluation for dozens of evaluations. Each evaluation opens a parallel region of its own and
  // counts the threads it got: once run 1 is done, run 0's regions have both threads.
  std::vector<int> team_sizes;  // of run 0's evaluations
  const LossFactory make_loss = [&](int run) -> LossFunction {
    if (run == 1) {
      return [](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
        g = 2.0 * x;
        return x.squaredNorm();
      };
    }
    return [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
      int team = 0;
#pragma omp parallel
      {
#pragma omp single
        team = omp_get_num_threads();
      }
      team_sizes.push_back(team);
      return slow_rosenbrock(x, g, std::chrono::milliseconds(1));
    };
  };
  const int levels = omp_get_max_active_levels(), threads = omp_get_max_threads();
  Options options;
  options.max_iterations = 40;
  options.runs = 2;
  options.concurrent_runs = 2;
  const Result r = from_the_classic_start(make_loss, options, {});
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_LT(r.runs[1].evaluations, 10);
  ASSERT_GT(team_sizes.size(), 20u);
  EXPECT_EQ(team_sizes.back(), 2) << "run 0, left alone, evaluates with both threads";
  EXPECT_EQ(omp_get_max_active_levels(), levels) << "the caller's nesting setting is restored";
  EXPECT_EQ(omp_get_max_threads(), threads);
}
#endif

struct Interrupt {};  // like the CLI's: not a std::exception

TEST(Minimise, AnInterruptFromOneRunStopsTheOthersAndIsRethrown) {
  // Evaluations of 1 ms: run 0 is interrupted at its third, by then run 1 (on the other thread)
  // has made a few of its 60 or more, and runs 2 and 3 never start.
  std::vector<int> calls(4, 0);
  const LossFactory make_loss = [&](int run) -> LossFunction {
    return [&calls, run](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
      ++calls[static_cast<std::size_t>(run)];
      return slow_rosenbrock(x, g, std::chrono::milliseconds(1));
    };
  };
  Options options;
  options.max_iterations = 60;
  options.runs = 4;
  options.concurrent_runs = 2;
  const auto interrupt_run_0 = [](const Progress& p) {
    if (p.run == 0 && p.evaluation == 3) throw Interrupt{};
  };
  EXPECT_THROW(from_the_classic_start(make_loss, options, interrupt_run_0), Interrupt);
  EXPECT_EQ(calls[0], 3);
  EXPECT_LT(calls[1], 30) << "run 1 stopped at its next evaluation";
  EXPECT_EQ(calls[2] + calls[3], 0) << "no run starts after an interrupt";
}

TEST(Minimise, RunsSharingOneLossCannotBeConcurrent) {
  Options options;
  options.runs = 2;
  options.concurrent_runs = 2;
  EXPECT_THROW(minimise(rosenbrock, Eigen::Vector2d(0, 0), {}, options), std::invalid_argument);
}

TEST(Minimise, RejectsBadOptions) {
  Options options;
  options.runs = 0;
  EXPECT_THROW(minimise(rosenbrock, Eigen::Vector2d(0, 0), {}, options), std::invalid_argument);
  options.runs = 1;
  options.time_budget_s = -1.0;
  EXPECT_THROW(minimise(rosenbrock, Eigen::Vector2d(0, 0), {}, options), std::invalid_argument);
  options.time_budget_s.reset();
  options.max_iterations = 0;
  EXPECT_THROW(minimise(rosenbrock, Eigen::Vector2d(0, 0), {}, options), std::invalid_argument);
  options.max_iterations = 1;
  options.max_evaluations = -1;
  EXPECT_THROW(minimise(rosenbrock, Eigen::Vector2d(0, 0), {}, options), std::invalid_argument);
  options.max_evaluations = 0;
  options.concurrent_runs = 0;
  EXPECT_THROW(minimise(rosenbrock, Eigen::Vector2d(0, 0), {}, options), std::invalid_argument);
}

}  // namespace
}  // namespace safepilco::optimiser
