// The trainer's one optimiser: L-BFGS (LBFGSpp) on unconstrained parameters, several runs (the
// first from x0, the others from restart(run)), keeping the best point ever evaluated. A failed
// evaluation (an exception such as a Cholesky failure, or a non-finite value or gradient) is
// recorded and seen by the line search as +inf, so it backtracks; it never propagates. Limits on
// iterations and evaluations per run, and an optional wall-clock budget over all runs, end the
// optimisation early with the best point. Used by the GP fit and by policy optimisation. Runs
// can be optimised at the same time, one thread each, with the result of running them in turn.
#ifndef SAFEPILCO_OPTIMISER_MINIMISE_H_
#define SAFEPILCO_OPTIMISER_MINIMISE_H_

#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace safepilco::optimiser {

// Returns the loss to minimise at x and writes its gradient into grad (already sized).
using LossFunction = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd& grad)>;
// Start point of run r >= 1 (run 0 starts from the given x0).
using RestartFunction = std::function<Eigen::VectorXd(int run)>;
// The loss of run r: runs optimised at the same time each need their own, so that a stateful
// loss (workspaces, a controller's parameters) is never shared between threads.
using LossFactory = std::function<LossFunction(int run)>;

struct Options {
  int max_iterations = 50;              // L-BFGS iterations per run
  int max_evaluations = 0;              // loss evaluations per run; 0: unlimited
  int runs = 1;                         // total runs
  int concurrent_runs = 1;              // runs optimised at the same time (OpenMP threads, shared by the runs going)
  std::optional<double> time_budget_s;  // over all runs
  double gradient_tolerance = 1e-6;     // on the gradient's norm
  double relative_ftol = 1e-10;         // stop when one iteration improves the loss less than this (relative)
  int memory = 10;                      // L-BFGS correction pairs (SciPy's maxcor)
  int max_line_search = 30;             // evaluations per line search
};

struct Progress {
  int run = 0;
  int evaluation = 0;  // within the run
  double loss = 0.0;   // of this evaluation
  double best_loss = 0.0;
};

struct RunReport {
  int iterations = 0;
  int evaluations = 0;
  int failed_evaluations = 0;
  double start_loss = 0.0;
  double best_loss = 0.0;  // +inf when no evaluation of the run was finite
  // "converged", "max_iterations", "max_evaluations", "time_budget", "start_not_finite",
  // "line_search: ..."
  std::string stop_reason;
  bool stopped_normally() const { return stop_reason == "converged" || stop_reason == "max_iterations"; }
};

struct Result {
  Eigen::VectorXd x;  // best point over all runs (x0 when no evaluation was finite)
  double loss = 0.0;  // there (+inf when no evaluation was finite)
  int best_run = 0;   // the earliest run on ties
  bool budget_exhausted = false;
  int iterations = 0;   // over all runs
  int evaluations = 0;  // over all runs
  std::vector<RunReport> runs;
  std::vector<std::string> failures;  // messages of failed evaluations (the first few per run)
};

// Throws std::invalid_argument for max_iterations < 1, max_evaluations < 0, runs < 1,
// concurrent_runs < 1, a budget that is not positive or a memory or line-search length below 1.
// Every run shares `loss`, so concurrent_runs must be 1.
Result minimise(const LossFunction& loss, const Eigen::VectorXd& x0, const RestartFunction& restart,
                const Options& options, const std::function<void(const Progress&)>& on_evaluation = {});

// Each run with its own loss, up to options.concurrent_runs at the same time. The result is the
// one of running them in turn, whatever concurrent_runs (only a time budget makes it depend on
// timing): make_loss and restart are called for every run, in run order, before any run starts,
// and the runs' best points, reports and failures are merged in run order. on_evaluation is
// called from one thread at a time; its best_loss is the best over the runs so far. The threads
// not running a run are lent to those that are: a run left alone once the others have finished
// evaluates with every thread in its loss's own parallel regions (nested OpenMP; the loss must
// give the same result whatever its thread count, as the trainer's objective does). An exception
// that is not a std::exception (from the loss or on_evaluation, such as an interrupt) stops the
// other runs at their next evaluation and is rethrown.
Result minimise(const LossFactory& make_loss, const Eigen::VectorXd& x0, const RestartFunction& restart,
                const Options& options, const std::function<void(const Progress&)>& on_evaluation = {});

}  // namespace safepilco::optimiser

#endif  // SAFEPILCO_OPTIMISER_MINIMISE_H_
