// Policy optimisation: L-BFGS (LBFGSpp) on unconstrained parameters, several runs (the first from
// the current parameters, the others from randomised restarts), keeping the best point ever
// evaluated. A failed evaluation (an exception such as a Cholesky failure, or a non-finite value
// or gradient) is recorded and seen by the line search as +inf, so it backtracks; it never
// propagates. An optional wall-clock budget ends the optimisation early with the best point.
#ifndef SAFEPILCO_LEARN_POLICY_OPTIMISER_H_
#define SAFEPILCO_LEARN_POLICY_OPTIMISER_H_

#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace safepilco::learn {

// Returns the loss to minimise at x and writes its gradient into grad (already sized).
using LossFunction = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd& grad)>;
// Start point of run r >= 1 (run 0 starts from the given x0).
using RestartFunction = std::function<Eigen::VectorXd(int run)>;

struct OptimiserOptions {
  int max_iterations = 50;  // L-BFGS iterations per run (the reference's maxiter)
  int runs = 1;             // total runs (the reference's `restarts` for the policy, Q17)
  std::optional<double> time_budget_s;  // over all runs
  double gradient_tolerance = 1e-6;
  int memory = 10;  // L-BFGS correction pairs (SciPy's maxcor)
};

struct OptimiserProgress {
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
  double best_loss = 0.0;
  std::string stop_reason;  // "converged", "max_iterations", "line_search: ...", "time_budget"
};

struct OptimiserResult {
  Eigen::VectorXd x;  // best point over all runs (x0 when nothing better was found)
  double loss = 0.0;
  int best_run = 0;
  bool budget_exhausted = false;
  std::vector<RunReport> runs;
  std::vector<std::string> failures;  // messages of failed evaluations (first few per run)
};

OptimiserResult minimise(const LossFunction& loss, const Eigen::VectorXd& x0, const RestartFunction& restart,
                         const OptimiserOptions& options,
                         const std::function<void(const OptimiserProgress&)>& on_evaluation = {});

}  // namespace safepilco::learn

#endif  // SAFEPILCO_LEARN_POLICY_OPTIMISER_H_
