#include "safepilco/optimiser/minimise.h"

#include <LBFGS.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace safepilco::optimiser {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::size_t kMaxFailureMessages = 3;

// Thrown through LBFGSpp to end a run; the best point is already recorded.
struct Stop {
  const char* reason;
};

// The function object LBFGSpp minimises: guards every evaluation and remembers the best point.
class GuardedLoss {
 public:
  GuardedLoss(const LossFunction& loss, int run, const Options& options, std::optional<Clock::time_point> deadline,
              const std::function<void(const Progress&)>& on_evaluation, Result& result)
      : loss_(loss),
        run_(run),
        options_(options),
        deadline_(deadline),
        on_evaluation_(on_evaluation),
        result_(result) {}

  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& grad) {
    if (deadline_ && Clock::now() >= *deadline_) throw Stop{"time_budget"};
    if (options_.max_evaluations > 0 && report.evaluations >= options_.max_evaluations) throw Stop{"max_evaluations"};
    ++report.evaluations;
    double value;
    try {
      value = loss_(x, grad);
      if (!std::isfinite(value) || !grad.allFinite()) throw std::runtime_error("non-finite loss or gradient");
    } catch (const std::exception& e) {
      ++report.failed_evaluations;
      if (report.failed_evaluations <= static_cast<int>(kMaxFailureMessages))
        result_.failures.push_back("run " + std::to_string(run_) + ": " + e.what());
      grad.setZero();
      value = std::numeric_limits<double>::infinity();
    }
    if (report.evaluations == 1) report.start_loss = value;
    if (value < report.best_loss) report.best_loss = value;
    if (value < result_.loss) {
      result_.loss = value;
      result_.x = x;
      result_.best_run = run_;
    }
    if (on_evaluation_) on_evaluation_({run_, report.evaluations, value, result_.loss});
    // There is no direction to follow from a start the loss cannot be computed at.
    if (report.evaluations == 1 && !std::isfinite(value)) throw Stop{"start_not_finite"};
    return value;
  }

  RunReport report{0, 0, 0, 0.0, std::numeric_limits<double>::infinity(), ""};

 private:
  const LossFunction& loss_;
  int run_;
  const Options& options_;
  std::optional<Clock::time_point> deadline_;
  const std::function<void(const Progress&)>& on_evaluation_;
  Result& result_;
};

void validate(const Options& options) {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("optimiser: " + what);
  };
  require(options.max_iterations >= 1, "max_iterations must be >= 1");
  require(options.max_evaluations >= 0, "max_evaluations must be >= 0");
  require(options.runs >= 1, "runs must be >= 1");
  require(!options.time_budget_s || *options.time_budget_s > 0.0, "the time budget must be positive");
  require(options.memory >= 1 && options.max_line_search >= 1, "memory and max_line_search must be >= 1");
}

}  // namespace

Result minimise(const LossFunction& loss, const Eigen::VectorXd& x0, const RestartFunction& restart,
                const Options& options, const std::function<void(const Progress&)>& on_evaluation) {
  validate(options);
  Result result;
  result.x = x0;
  result.loss = std::numeric_limits<double>::infinity();
  std::optional<Clock::time_point> deadline;
  if (options.time_budget_s)
    deadline = Clock::now() +
               std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(*options.time_budget_s));

  LBFGSpp::LBFGSParam<double> param;
  param.m = options.memory;
  param.max_iterations = options.max_iterations;
  param.epsilon = options.gradient_tolerance;
  param.epsilon_rel = 0.0;
  param.past = 1;
  param.delta = options.relative_ftol;
  param.max_linesearch = options.max_line_search;
  param.linesearch = LBFGSpp::LBFGS_LINESEARCH_BACKTRACKING_STRONG_WOLFE;
  for (int run = 0; run < options.runs && !result.budget_exhausted; ++run) {
    Eigen::VectorXd x = run == 0 ? x0 : restart(run);
    GuardedLoss guarded(loss, run, options, deadline, on_evaluation, result);
    try {
      LBFGSpp::LBFGSSolver<double> solver(param);
      double fx = 0.0;
      guarded.report.iterations = solver.minimize(guarded, x, fx);
      guarded.report.stop_reason = guarded.report.iterations >= options.max_iterations ? "max_iterations" : "converged";
    } catch (const Stop& stop) {
      guarded.report.stop_reason = stop.reason;
      result.budget_exhausted = guarded.report.stop_reason == "time_budget";
    } catch (const std::exception& e) {
      // LBFGSpp gives up when the line search cannot decrease the loss; the best point stays.
      guarded.report.stop_reason = std::string("line_search: ") + e.what();
    }
    result.iterations += guarded.report.iterations;
    result.evaluations += guarded.report.evaluations;
    result.runs.push_back(guarded.report);
  }
  if (!std::isfinite(result.loss)) result.x = x0;
  return result;
}

}  // namespace safepilco::optimiser
