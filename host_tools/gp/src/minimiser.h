// L-BFGS (LBFGSpp) that keeps the best point it evaluated, survives line-search failures and
// non-finite objective values, and limits iterations and evaluations.
#ifndef SAFEPILCO_GP_SRC_MINIMISER_H_
#define SAFEPILCO_GP_SRC_MINIMISER_H_

#include <Eigen/Dense>
#include <functional>
#include <string>

namespace safepilco::gp::detail {

struct MinimiserSettings {
  int max_iterations = 300;
  int max_evaluations = 0;  // 0: unlimited
  double gradient_tolerance = 1e-5;
  double relative_ftol = 1e-10;
};

struct MinimiserResult {
  Eigen::VectorXd x;  // best point evaluated
  double f = 0;       // objective there (+inf if no finite value was seen)
  int iterations = 0;
  int evaluations = 0;
  std::string stop_reason;  // empty when L-BFGS stopped normally (converged or iteration limit)
};

// f(x, grad) returns the objective and writes its gradient; it returns +inf where the objective
// cannot be computed (the line search then backtracks).
using Objective = std::function<double(const Eigen::VectorXd&, Eigen::VectorXd&)>;

MinimiserResult minimise(const Objective& f, const Eigen::VectorXd& x0,
                         const MinimiserSettings& settings);

}  // namespace safepilco::gp::detail

#endif  // SAFEPILCO_GP_SRC_MINIMISER_H_
