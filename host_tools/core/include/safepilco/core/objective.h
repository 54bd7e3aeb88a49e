// The policy objective J(theta) = sum_t gamma^t E[c(x_t)] over a moment-matching rollout, and its
// gradient by reverse mode through the H steps.
//   ScoredSteps::kReference: t = 0..H-1 (the Python reference's predict(), algorithm.md 3.10);
//   ScoredSteps::kMatlab:    t = 1..H   (MATLAB value.m, reference-vectors.md 4.9).
// c is any StateCost (a cost to minimise, or a reward to maximise: J is the plain sum either way).
// score_rollout is the one place this sum and its adjoints are formed: learn's planning
// objective adds its risk term to it.
#ifndef SAFEPILCO_CORE_OBJECTIVE_H_
#define SAFEPILCO_CORE_OBJECTIVE_H_

#include <Eigen/Dense>
#include <vector>

#include "safepilco/core/rollout.h"
#include "safepilco/core/state_cost.h"

namespace safepilco::core {

enum class ScoredSteps { kReference, kMatlab };

struct ObjectiveOptions {
  int horizon = 30;
  double gamma = 1.0;
  ScoredSteps scored = ScoredSteps::kReference;
};

struct ObjectiveValue {
  double value = 0.0;
  Eigen::VectorXd gradient;       // dJ/dtheta (empty when not requested)
  std::vector<double> step_mean;  // E[c(x_t)] for the scored t, in order
  std::vector<double> step_variance;
};

// J over the marginals of a rollout that has run at least scored time H-1 steps, with
// E[c(x_t)] and Var[c(x_t)] per scored step. With dm and dS (one entry per rollout time, each
// already sized D or D x D), adds scale * dJ/dm_t and scale * dJ/dS_t into them.
ObjectiveValue score_rollout(const Rollout& rollout, const StateCost& cost, const ObjectiveOptions& options,
                             double scale = 1.0, std::vector<Eigen::VectorXd>* dm = nullptr,
                             std::vector<Eigen::MatrixXd>* dS = nullptr);

// Time index of the k-th scored term.
int scored_time(const ObjectiveOptions& options, int k);

class Objective {
 public:
  // Keeps references to propagator and cost.
  Objective(const Propagator& propagator, const StateCost& cost, ObjectiveOptions options);

  ObjectiveValue evaluate(const Eigen::VectorXd& m0, const Eigen::MatrixXd& S0, bool with_gradient);
  const Rollout& rollout() const { return rollout_; }
  const ObjectiveOptions& options() const { return options_; }

 private:
  const StateCost* cost_;
  ObjectiveOptions options_;
  Rollout rollout_;
};

}  // namespace safepilco::core

#endif  // SAFEPILCO_CORE_OBJECTIVE_H_
