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

int Objective::scored_time(int k) const { return options_.scored == ScoredSteps::kMatlab ? k + 1 : k; }

double Objective::weight(int k) const { return std::pow(options_.gamma, scored_time(k)); }

ObjectiveValue Objective::evaluate(const Eigen::VectorXd& m0, const Eigen::MatrixXd& S0,
                                   bool with_gradient) {
  const int H = options_.horizon;
  rollout_.forward(m0, S0, scored_time(H - 1));
  ObjectiveValue out;
  for (int k = 0; k < H; ++k) {
    const int t = scored_time(k);
    const CostMoments c = cost_->moments(rollout_.mean(t), rollout_.covariance(t));
    out.value += weight(k) * c.mean;
    out.step_mean.push_back(c.mean);
    out.step_variance.push_back(c.variance);
  }
  if (!with_gradient) return out;
  const auto n = static_cast<size_t>(rollout_.steps()) + 1;
  const Eigen::Index D = rollout_.mean(0).size();
  std::vector<Eigen::VectorXd> dm(n, Eigen::VectorXd::Zero(D));
  std::vector<Eigen::MatrixXd> dS(n, Eigen::MatrixXd::Zero(D, D));
  for (int k = 0; k < H; ++k) {
    const auto t = static_cast<size_t>(scored_time(k));
    cost_->backward(rollout_.mean(static_cast<int>(t)), rollout_.covariance(static_cast<int>(t)),
                    weight(k), 0.0, Eigen::VectorXd(), dm[t], dS[t]);
  }
  out.gradient = rollout_.backward(dm, dS).dparams;
  return out;
}

}  // namespace safepilco::core
