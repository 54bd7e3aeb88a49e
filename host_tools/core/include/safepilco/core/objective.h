// The policy objective J(theta) = sum_t gamma^t E[c(x_t)] over a moment-matching rollout, and its
// gradient by reverse mode through the H steps.
//   ScoredSteps::kReference: t = 0..H-1 (the Python reference's predict(), algorithm.md 3.10);
//   ScoredSteps::kMatlab:    t = 1..H   (MATLAB value.m, reference-vectors.md 4.9).
// c is any StateCost (a cost to minimise, or a reward to maximise: J is the plain sum either way).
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
  Eigen::VectorXd gradient;        // dJ/dtheta (empty when not requested)
  std::vector<double> step_mean;   // E[c(x_t)] for the scored t, in order
  std::vector<double> step_variance;
};

class Objective {
 public:
  // Keeps references to propagator and cost.
  Objective(const Propagator& propagator, const StateCost& cost, ObjectiveOptions options);

  ObjectiveValue evaluate(const Eigen::VectorXd& m0, const Eigen::MatrixXd& S0,
                          bool with_gradient);
  const Rollout& rollout() const { return rollout_; }
  const ObjectiveOptions& options() const { return options_; }

  // Time index of the k-th scored term and its weight gamma^t.
  int scored_time(int k) const;
  double weight(int k) const;

 private:
  const StateCost* cost_;
  ObjectiveOptions options_;
  Rollout rollout_;
};

}  // namespace safepilco::core

#endif  // SAFEPILCO_CORE_OBJECTIVE_H_
