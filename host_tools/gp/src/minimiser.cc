#include "minimiser.h"

#include <LBFGS.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace safepilco::gp::detail {
namespace {

struct EvaluationLimit {};

// The functor LBFGSpp calls: counts evaluations, records the best finite point, and maps any
// non-finite value or gradient to +inf so that the line search backtracks.
class Tracked {
 public:
  Tracked(const Objective& f, int max_evaluations, MinimiserResult* result)
      : f_(f), max_evaluations_(max_evaluations), result_(result) {}

  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& grad) {
    if (max_evaluations_ > 0 && result_->evaluations >= max_evaluations_) throw EvaluationLimit{};
    ++result_->evaluations;
    double value = f_(x, grad);
    if (!std::isfinite(value) || !grad.allFinite()) {
      grad.setZero();
      return std::numeric_limits<double>::infinity();
    }
    if (value < result_->f) {
      result_->f = value;
      result_->x = x;
    }
    return value;
  }

 private:
  const Objective& f_;
  int max_evaluations_;
  MinimiserResult* result_;
};

}  // namespace

MinimiserResult minimise(const Objective& f, const Eigen::VectorXd& x0,
                         const MinimiserSettings& settings) {
  MinimiserResult result;
  result.x = x0;
  result.f = std::numeric_limits<double>::infinity();
  Tracked tracked(f, settings.max_evaluations, &result);

  LBFGSpp::LBFGSParam<double> param;
  param.m = 10;
  param.epsilon = settings.gradient_tolerance;
  param.epsilon_rel = 0.0;
  param.past = 1;
  param.delta = settings.relative_ftol;
  param.max_iterations = settings.max_iterations;
  param.linesearch = LBFGSpp::LBFGS_LINESEARCH_BACKTRACKING_STRONG_WOLFE;
  param.max_linesearch = 40;
  LBFGSpp::LBFGSSolver<double> solver(param);

  Eigen::VectorXd x = x0;
  double fx = 0;
  try {
    // A non-finite start is reported, not optimised from.
    Eigen::VectorXd g(x0.size());
    if (!std::isfinite(tracked(x0, g))) {
      result.stop_reason = "objective not finite at the start point";
      return result;
    }
    result.iterations = solver.minimize(tracked, x, fx);
  } catch (const EvaluationLimit&) {
    result.stop_reason = "evaluation limit reached";
  } catch (const std::exception& e) {
    // Line search failures: the best point seen so far is kept.
    result.stop_reason = std::string("line search stopped: ") + e.what();
  }
  return result;
}

}  // namespace safepilco::gp::detail
