// The planning objective of PILCO and SafePILCO over a moment-matched H-step prediction
// x_0 ~ N(m_init, S_init), x_{t+1} = propagate(x_t):
//
//   R = sum_{t=0}^{H-1} E[r(x_t)]      (algorithm.md §3.10: pre-propagation states, undiscounted;
//                                      the paper's R = sum_{t=1}^{T} E[r(x_t)] with x_1 initial)
//   Q = prod_{t=0}^{H} q(x_t),  q(x) = P(x in safe set)   (paper §3: probability of staying safe)
//   J = R            (PILCO)
//   J = R + xi * Q   (SafePILCO, xi > 0; the reference's mu = -xi up to a constant)
//
// Q includes x_H, the last state an H-step episode visits (the reference stops at x_{H-1}).
// With several initial distributions J is their mean and the risk 1 - Q is the worst one.
// The gradient dJ/dtheta is exact: per-step adjoints of R and Q back-propagated by core::Rollout.
// R and its adjoints are core's objective (core::score_rollout, ScoredSteps::kReference); this
// class adds the safety term, the initial distributions and the controller's parameters.
#ifndef SAFEPILCO_LEARN_OBJECTIVE_H_
#define SAFEPILCO_LEARN_OBJECTIVE_H_

#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "safepilco/core/gp_posterior.h"
#include "safepilco/core/objective.h"
#include "safepilco/core/propagation.h"
#include "safepilco/core/rollout.h"
#include "safepilco/core/state_cost.h"
#include "safepilco/learn/controllers.h"
#include "safepilco/learn/safe_probability.h"
#include "safepilco/learn/task.h"

namespace safepilco::learn {

// The task's reward in planning coordinates x~ = (x - mean) / std (empty vectors: identity).
// Linear rewards lose their constant w'mean, which reward_offset() returns per step. Weights
// stated in planning units (RewardSpec::weights_normalised) are used as they are. Throws
// std::invalid_argument naming the field for inconsistent sizes.
std::unique_ptr<core::StateCost> make_planning_reward(const RewardSpec& spec, Eigen::Index state_dim,
                                                      const Eigen::VectorXd& mean = {},
                                                      const Eigen::VectorXd& std = {});
double reward_offset(const RewardSpec& spec, const Eigen::VectorXd& mean, const Eigen::VectorXd& std);

struct Prediction {
  double objective = 0.0;                     // J
  double predicted_return = 0.0;              // R (mean over initial distributions)
  double safe_probability = 1.0;              // Q (worst initial distribution)
  double risk = 0.0;                          // 1 - Q
  double risk_error = 0.0;                    // quasi-Monte-Carlo standard error carried into Q (0 when exact)
  std::vector<double> step_safe_probability;  // q(x_t), t = 0..H, worst initial distribution
  Eigen::VectorXd gradient;                   // dJ/dtheta (empty unless requested)
};

class PlanningObjective {
 public:
  // Keeps references to model, controller and reward. initial_states are in planning
  // coordinates; `safe` selects J = R + xi Q (the risk is computed in either mode when the
  // region is not empty); `noise` selects PILCO's latent propagation or the noisy state
  // prediction (TaskConfig::predict_with_noise).
  PlanningObjective(const core::GpPosterior& model, TrainableController& controller, const core::StateCost& reward,
                    SafeRegion region, std::vector<InitialState> initial_states, int horizon, bool safe,
                    core::PredictionNoise noise);
  PlanningObjective(const PlanningObjective&) = delete;
  PlanningObjective& operator=(const PlanningObjective&) = delete;

  void set_xi(double xi) { xi_ = xi; }
  double xi() const { return xi_; }
  int horizon() const { return horizon_; }

  // Sets the controller's parameters to theta and predicts. Throws what the numerical core
  // throws (the policy optimiser contains it).
  Prediction evaluate(const Eigen::VectorXd& theta, bool with_gradient);
  // The marginals (m_t, S_t), t = 0..H, of the last evaluation for initial distribution i.
  const core::Rollout& rollout(std::size_t i = 0) const { return *rollouts_[i]; }

 private:
  TrainableController* controller_;
  const core::StateCost* reward_;
  SafeRegion region_;
  std::vector<InitialState> initial_states_;
  int horizon_;
  bool safe_;
  double xi_ = 1.0;
  core::Propagator propagator_;
  std::vector<std::unique_ptr<core::Rollout>> rollouts_;
};

}  // namespace safepilco::learn

#endif  // SAFEPILCO_LEARN_OBJECTIVE_H_
