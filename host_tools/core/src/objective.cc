#include "safepilco/core/objective.h"

#include <cmath>
#include <stdexcept>

namespace safepilco::core {

Objective::Objective(const Propagator& propagator, const StateCost& cost, ObjectiveOptions options)
    : cost_(&cost), options_(options), rollout_(propagator) {
  if (options_.horizon < 1) throw std::invalid_argument("Objective: horizon must be >= 1");
  if (cost.state_dim() != propagator.state_dim()) {
    throw std::invalid_argument("Objective: cost and dynamics state dimensions differ");
  }
}

int scored_time(const ObjectiveOptions& options, int k) { return options.scored == ScoredSteps::kMatlab ? k + 1 : k; }

ObjectiveValue score_rollout(const Rollout& rollout, const StateCost& cost, const ObjectiveOptions& options,
                             double scale, std::vector<Eigen::VectorXd>* dm, std::vector<Eigen::MatrixXd>* dS) {
  ObjectiveValue out;
  for (int k = 0; k < options.horizon; ++k) {
    const int t = scored_time(options, k);
    const double weight = std::pow(options.gamma, t);
    const CostMoments c = cost.moments(rollout.mean(t), rollout.covariance(t));
    out.value += weight * c.mean;
    out.step_mean.push_back(c.mean);
    out.step_variance.push_back(c.variance);
    if (dm && dS) {
      const auto ut = static_cast<std::size_t>(t);
      cost.backward(rollout.mean(t), rollout.covariance(t), scale * weight, 0.0, Eigen::VectorXd(), (*dm)[ut],
                    (*dS)[ut]);
    }
  }
  return out;
}

ObjectiveValue Objective::evaluate(const Eigen::VectorXd& m0, const Eigen::MatrixXd& S0, bool with_gradient) {
  rollout_.forward(m0, S0, scored_time(options_, options_.horizon - 1), /*with_tapes=*/with_gradient);
  if (!with_gradient) return score_rollout(rollout_, *cost_, options_);
  const auto n = static_cast<size_t>(rollout_.steps()) + 1;
  const Eigen::Index D = rollout_.mean(0).size();
  std::vector<Eigen::VectorXd> dm(n, Eigen::VectorXd::Zero(D));
  std::vector<Eigen::MatrixXd> dS(n, Eigen::MatrixXd::Zero(D, D));
  ObjectiveValue out = score_rollout(rollout_, *cost_, options_, 1.0, &dm, &dS);
  out.gradient = rollout_.backward(dm, dS).dparams;
  return out;
}

}  // namespace safepilco::core
