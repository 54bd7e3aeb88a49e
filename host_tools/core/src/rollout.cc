// MATLAB pred.m plus a reverse pass: adjoints flow from x_H back to x_0, each step's tape reused.
#include "safepilco/core/rollout.h"

#include <stdexcept>

namespace safepilco::core {

Rollout::Rollout(const Propagator& propagator) : propagator_(&propagator) {}

void Rollout::forward(const Eigen::VectorXd& m0, const Eigen::MatrixXd& S0, int steps, bool with_tapes) {
  if (steps < 0) throw std::invalid_argument("Rollout::forward: negative number of steps");
  const auto n = static_cast<size_t>(steps);
  steps_ = steps;
  taped_ = false;
  means_.resize(n + 1);
  covs_.resize(n + 1);
  while (with_tapes && tapes_.size() < n) tapes_.push_back(propagator_->make_tape());
  means_[0] = m0;
  covs_[0] = S0;
  for (size_t t = 0; t < n; ++t) {
    propagator_->forward(means_[t], covs_[t], with_tapes ? tapes_[t].get() : nullptr, &means_[t + 1], &covs_[t + 1]);
  }
  taped_ = with_tapes;
}

RolloutGradient Rollout::backward(const std::vector<Eigen::VectorXd>& dm,
                                  const std::vector<Eigen::MatrixXd>& dS) const {
  const auto n = static_cast<size_t>(steps_);
  if (!taped_) throw std::logic_error("Rollout::backward: the last forward kept no tapes (with_tapes = false)");
  if (dm.size() != n + 1 || dS.size() != n + 1) {
    throw std::invalid_argument("Rollout::backward: need steps + 1 adjoints for means and covariances");
  }
  const Eigen::Index D = propagator_->state_dim();
  RolloutGradient g;
  g.dparams = Eigen::VectorXd::Zero(propagator_->controller().num_params());
  Eigen::VectorXd am = dm[n].size() != 0 ? dm[n] : Eigen::VectorXd::Zero(D);
  Eigen::MatrixXd aS = dS[n].size() != 0 ? dS[n] : Eigen::MatrixXd::Zero(D, D);
  for (size_t t = n; t-- > 0;) {
    Eigen::VectorXd pm = dm[t].size() != 0 ? dm[t] : Eigen::VectorXd::Zero(D);
    Eigen::MatrixXd pS =
        dS[t].size() != 0 ? Eigen::MatrixXd(0.5 * (dS[t] + dS[t].transpose())) : Eigen::MatrixXd::Zero(D, D);
    propagator_->backward(*tapes_[t], am, aS, pm, pS, g.dparams);
    am = std::move(pm);
    aS = std::move(pS);
  }
  g.dm0 = std::move(am);
  g.dS0 = 0.5 * (aS + aS.transpose());
  return g;
}

}  // namespace safepilco::core
