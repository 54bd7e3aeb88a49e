#include "safepilco/optimiser/minimise.h"

#include <LBFGS.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace safepilco::optimiser {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::size_t kMaxFailureMessages = 3;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Thrown through LBFGSpp to end a run; the best point is already recorded.
struct Stop {
  const char* reason;
};

// What one run leaves behind, merged into the Result in run order.
struct RunOutcome {
  bool started = false;
  RunReport report{0, 0, 0, 0.0, kInf, ""};
  Eigen::VectorXd best_x;
  double best = kInf;
  std::vector<std::string> failures;
  std::exception_ptr error;  // neither a Stop nor a std::exception: rethrown by minimise
};

// What the runs share: the deadline, the progress hook (one caller at a time) with the best loss
// over the runs so far, and the signal to stop.
struct SharedState {
  explicit SharedState(const std::function<void(const Progress&)>& hook) : on_evaluation(hook) {}
  std::optional<Clock::time_point> deadline;
  const std::function<void(const Progress&)>& on_evaluation;
  std::mutex progress_mutex;
  double best_loss = kInf;  // under progress_mutex
  std::atomic<bool> stop_all{false};
  std::atomic<bool> budget_hit{false};
  // Runs at the same time: the threads they share out, and how many runs hold one now.
  int threads = 1;
  std::atomic<int> active_runs{0};
};

// The threads the calling run's next evaluation may use for its own parallel regions: its share
// of those not running a run, so that a run left alone when the others have finished is not
// left on one thread while the rest wait. The calling run is one of the active runs, and there
// are never more of those than threads.
void share_out_threads(const SharedState& shared) {
#ifdef _OPENMP
  if (shared.threads > 1) omp_set_num_threads(shared.threads / shared.active_runs.load());
#else
  (void)shared;
#endif
}

// The function object LBFGSpp minimises: guards every evaluation and remembers the run's best point.
class GuardedLoss {
 public:
  GuardedLoss(const LossFunction& loss, int run, const Options& options, SharedState& shared, RunOutcome& outcome)
      : loss_(loss), run_(run), options_(options), shared_(shared), outcome_(outcome) {}

  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& grad) {
    RunReport& report = outcome_.report;
    if (shared_.stop_all) throw Stop{"stopped"};
    if (shared_.deadline && Clock::now() >= *shared_.deadline) throw Stop{"time_budget"};
    if (options_.max_evaluations > 0 && report.evaluations >= options_.max_evaluations) throw Stop{"max_evaluations"};
    ++report.evaluations;
    share_out_threads(shared_);
    double value;
    try {
      value = loss_(x, grad);
      if (!std::isfinite(value) || !grad.allFinite()) throw std::runtime_error("non-finite loss or gradient");
    } catch (const std::exception& e) {
      ++report.failed_evaluations;
      if (report.failed_evaluations <= static_cast<int>(kMaxFailureMessages))
        outcome_.failures.push_back("run " + std::to_string(run_) + ": " + e.what());
      grad.setZero();
      value = kInf;
    }
    if (report.evaluations == 1) report.start_loss = value;
    if (value < report.best_loss) report.best_loss = value;
    if (value < outcome_.best) {
      outcome_.best = value;
      outcome_.best_x = x;
    }
    if (shared_.on_evaluation) {
      const std::lock_guard<std::mutex> lock(shared_.progress_mutex);
      if (value < shared_.best_loss) shared_.best_loss = value;
      shared_.on_evaluation({run_, report.evaluations, value, shared_.best_loss});
    }
    // There is no direction to follow from a start the loss cannot be computed at.
    if (report.evaluations == 1 && !std::isfinite(value)) throw Stop{"start_not_finite"};
    return value;
  }

 private:
  const LossFunction& loss_;
  int run_;
  const Options& options_;
  SharedState& shared_;
  RunOutcome& outcome_;
};

void validate(const Options& options) {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("optimiser: " + what);
  };
  require(options.max_iterations >= 1, "max_iterations must be >= 1");
  require(options.max_evaluations >= 0, "max_evaluations must be >= 0");
  require(options.runs >= 1, "runs must be >= 1");
  require(options.concurrent_runs >= 1, "concurrent_runs must be >= 1");
  require(!options.time_budget_s || *options.time_budget_s > 0.0, "the time budget must be positive");
  require(options.memory >= 1 && options.max_line_search >= 1, "memory and max_line_search must be >= 1");
}

LBFGSpp::LBFGSParam<double> solver_parameters(const Options& options) {
  LBFGSpp::LBFGSParam<double> param;
  param.m = options.memory;
  param.max_iterations = options.max_iterations;
  param.epsilon = options.gradient_tolerance;
  param.epsilon_rel = 0.0;
  param.past = 1;
  param.delta = options.relative_ftol;
  param.max_linesearch = options.max_line_search;
  param.linesearch = LBFGSpp::LBFGS_LINESEARCH_BACKTRACKING_STRONG_WOLFE;
  return param;
}

// One L-BFGS run from x; nothing leaves it but its outcome. A run does not start once the budget
// is spent or another run asked all to stop, as no further run starts after it in turn.
void run_one(const LossFunction& loss, int run, Eigen::VectorXd x, const Options& options, SharedState& shared,
             RunOutcome& outcome) {
  if (shared.budget_hit || shared.stop_all) return;
  outcome.started = true;
  GuardedLoss guarded(loss, run, options, shared, outcome);
  try {
    const LBFGSpp::LBFGSParam<double> param = solver_parameters(options);  // the solver keeps a reference
    LBFGSpp::LBFGSSolver<double> solver(param);
    double fx = 0.0;
    outcome.report.iterations = solver.minimize(guarded, x, fx);
    outcome.report.stop_reason = outcome.report.iterations >= options.max_iterations ? "max_iterations" : "converged";
  } catch (const Stop& stop) {
    outcome.report.stop_reason = stop.reason;
    if (outcome.report.stop_reason == "time_budget") shared.budget_hit = true;
  } catch (const std::exception& e) {
    // LBFGSpp gives up when the line search cannot decrease the loss; the best point stays.
    outcome.report.stop_reason = std::string("line_search: ") + e.what();
  } catch (...) {
    outcome.error = std::current_exception();
    shared.stop_all = true;
  }
}

}  // namespace

Result minimise(const LossFunction& loss, const Eigen::VectorXd& x0, const RestartFunction& restart,
                const Options& options, const std::function<void(const Progress&)>& on_evaluation) {
  if (options.concurrent_runs != 1) {
    throw std::invalid_argument("optimiser: runs sharing one loss cannot be optimised at the same time");
  }
  return minimise([&loss](int) { return loss; }, x0, restart, options, on_evaluation);
}

Result minimise(const LossFactory& make_loss, const Eigen::VectorXd& x0, const RestartFunction& restart,
                const Options& options, const std::function<void(const Progress&)>& on_evaluation) {
  validate(options);
  SharedState shared(on_evaluation);
  if (options.time_budget_s)
    shared.deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>(*options.time_budget_s));
  const auto runs = static_cast<std::size_t>(options.runs);
  std::vector<Eigen::VectorXd> starts{x0};
  std::vector<LossFunction> losses;
  for (int run = 0; run < options.runs; ++run) {
    if (run > 0) starts.push_back(restart(run));
    losses.push_back(make_loss(run));
  }
  std::vector<RunOutcome> outcomes(runs);
  const int threads = std::min(options.concurrent_runs, options.runs);
  if (threads > 1) {
    shared.threads = threads;
#ifdef _OPENMP
    // A run's evaluations may open parallel regions of their own with the threads it is lent.
    const int levels = omp_get_max_active_levels();
    omp_set_max_active_levels(std::max(levels, 2));
#endif
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (int run = 0; run < options.runs; ++run) {
      const auto r = static_cast<std::size_t>(run);
      ++shared.active_runs;
      run_one(losses[r], run, starts[r], options, shared, outcomes[r]);
      --shared.active_runs;
    }
#ifdef _OPENMP
    omp_set_max_active_levels(levels);
#endif
  } else {
    for (std::size_t r = 0; r < runs; ++r)
      run_one(losses[r], static_cast<int>(r), starts[r], options, shared, outcomes[r]);
  }

  Result result;
  result.x = x0;
  result.loss = kInf;
  for (std::size_t r = 0; r < runs; ++r) {
    RunOutcome& o = outcomes[r];
    if (o.error) std::rethrow_exception(o.error);
    if (!o.started) continue;
    if (o.best < result.loss) {  // strict: the earliest run on ties
      result.loss = o.best;
      result.x = o.best_x;
      result.best_run = static_cast<int>(r);
    }
    result.budget_exhausted = result.budget_exhausted || o.report.stop_reason == "time_budget";
    result.iterations += o.report.iterations;
    result.evaluations += o.report.evaluations;
    result.failures.insert(result.failures.end(), o.failures.begin(), o.failures.end());
    result.runs.push_back(o.report);
  }
  return result;
}

}  // namespace safepilco::optimiser
