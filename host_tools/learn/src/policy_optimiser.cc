#include "safepilco/learn/policy_optimiser.h"

#include <LBFGS.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace safepilco::learn {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::size_t kMaxFailureMessages = 3;

struct BudgetExhausted {};

// The function object LBFGSpp minimises: guards every evaluation and remembers the best point.
class GuardedLoss {
 public:
  GuardedLoss(const LossFunction& loss, int run, Clock::time_point deadline, bool has_deadline,
              const std::function<void(const OptimiserProgress&)>& on_evaluation, OptimiserResult& result)
      : loss_(loss),
        run_(run),
        deadline_(deadline),
        has_deadline_(has_deadline),
        on_evaluation_(on_evaluation),
        result_(result) {}

  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& grad) {
    if (has_deadline_ && Clock::now() >= deadline_) throw BudgetExhausted{};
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
    return value;
  }

  RunReport report{0, 0, 0, 0.0, std::numeric_limits<double>::infinity(), ""};

 private:
  const LossFunction& loss_;
  int run_;
  Clock::time_point deadline_;
  bool has_deadline_;
  const std::function<void(const OptimiserProgress&)>& on_evaluation_;
  OptimiserResult& result_;
};

}  // namespace

OptimiserResult minimise(const LossFunction& loss, const Eigen::VectorXd& x0, const RestartFunction& restart,
                         const OptimiserOptions& options,
                         const std::function<void(const OptimiserProgress&)>& on_evaluation) {
  if (options.max_iterations < 1) throw std::invalid_argument("policy optimiser: max_iterations must be >= 1");
  if (options.runs < 1) throw std::invalid_argument("policy optimiser: runs must be >= 1");
  if (options.time_budget_s && !(*options.time_budget_s > 0.0))
    throw std::invalid_argument("policy optimiser: the time budget must be positive");
  OptimiserResult result;
  result.x = x0;
  result.loss = std::numeric_limits<double>::infinity();
  const Clock::time_point start = Clock::now();
  const Clock::time_point deadline =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.time_budget_s.value_or(0.0)));

  LBFGSpp::LBFGSParam<double> param;
  param.m = options.memory;
  param.max_iterations = options.max_iterations;
  param.epsilon = options.gradient_tolerance;
  param.epsilon_rel = 0.0;
  param.past = 1;
  param.delta = 1e-10;
  param.max_linesearch = 30;
  param.linesearch = LBFGSpp::LBFGS_LINESEARCH_BACKTRACKING_STRONG_WOLFE;
  for (int run = 0; run < options.runs && !result.budget_exhausted; ++run) {
    Eigen::VectorXd x = run == 0 ? x0 : restart(run);
    GuardedLoss guarded(loss, run, deadline, options.time_budget_s.has_value(), on_evaluation, result);
    try {
      LBFGSpp::LBFGSSolver<double> solver(param);
      double fx = 0.0;
      guarded.report.iterations = solver.minimize(guarded, x, fx);
      guarded.report.stop_reason =
          guarded.report.iterations >= options.max_iterations ? "max_iterations" : "converged";
    } catch (const BudgetExhausted&) {
      result.budget_exhausted = true;
      guarded.report.stop_reason = "time_budget";
    } catch (const std::exception& e) {
      // LBFGSpp gives up when the line search cannot decrease the loss; the best point stays.
      guarded.report.stop_reason = std::string("line_search: ") + e.what();
    }
    result.runs.push_back(guarded.report);
  }
  if (!std::isfinite(result.loss)) result.x = x0;
  return result;
}

}  // namespace safepilco::learn
