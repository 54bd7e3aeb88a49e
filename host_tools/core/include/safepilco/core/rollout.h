// H-step moment-matching prediction (MATLAB pred.m) with a reverse pass for arbitrary per-step
// terms: forward() stores (m_t, S_t) for t = 0..H and every step's tape; backward() takes the
// adjoints dJ/dm_t, dJ/dS_t of any objective J built from those marginals and returns dJ/dtheta
// (controller parameters, MATLAB unwrap order) and dJ/d(m_0, S_0).
#ifndef SAFEPILCO_CORE_ROLLOUT_H_
#define SAFEPILCO_CORE_ROLLOUT_H_

#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "safepilco/core/propagation.h"

namespace safepilco::core {

struct RolloutGradient {
  Eigen::VectorXd dparams;
  Eigen::VectorXd dm0;
  Eigen::MatrixXd dS0;  // symmetric
};

class Rollout {
 public:
  explicit Rollout(const Propagator& propagator);  // keeps a reference

  // x_0 = N(m0, S0), then `steps` propagations. Reuses the tapes of earlier calls. With
  // with_tapes false it keeps none (the value alone: no unit gradients of the moment-matching
  // pairs, about a third less work per step) and backward() refuses until the next taped forward.
  void forward(const Eigen::VectorXd& m0, const Eigen::MatrixXd& S0, int steps, bool with_tapes = true);

  int steps() const { return steps_; }
  const Eigen::VectorXd& mean(int t) const { return means_[static_cast<size_t>(t)]; }
  const Eigen::MatrixXd& covariance(int t) const { return covs_[static_cast<size_t>(t)]; }
  const StepTape& tape(int t) const { return *tapes_[static_cast<size_t>(t)]; }  // step t -> t+1 (taped forward)
  bool taped() const { return taped_; }

  // dm, dS: steps + 1 entries each (t = 0..steps); an empty entry means zero. The adjoints are
  // for the marginals as given (only the symmetric part of dS_t matters).
  RolloutGradient backward(const std::vector<Eigen::VectorXd>& dm, const std::vector<Eigen::MatrixXd>& dS) const;

 private:
  const Propagator* propagator_;
  int steps_ = 0;
  bool taped_ = false;
  std::vector<Eigen::VectorXd> means_;
  std::vector<Eigen::MatrixXd> covs_;
  std::vector<std::unique_ptr<StepTape>> tapes_;
};

}  // namespace safepilco::core

#endif  // SAFEPILCO_CORE_ROLLOUT_H_
