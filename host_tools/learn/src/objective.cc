#include "safepilco/learn/objective.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace safepilco::learn {

std::unique_ptr<core::StateCost> make_planning_reward(const RewardSpec& spec, Eigen::Index state_dim,
                                                      const Eigen::VectorXd& mean, const Eigen::VectorXd& std) {
  const Eigen::Index D = state_dim;
  const bool normalise = mean.size() > 0;
  if (normalise && (mean.size() != D || std.size() != D))
    throw std::invalid_argument("reward: normalisation mean/std must have the state dimension");
  const Eigen::VectorXd scale = normalise ? std : Eigen::VectorXd::Ones(D);
  const Eigen::VectorXd shift = normalise ? mean : Eigen::VectorXd::Zero(D);
  switch (spec.kind) {
    case RewardKind::kExponential: {
      if (spec.target.size() != D) throw std::invalid_argument("reward: target must have the state dimension");
      if (spec.weights.rows() != D || spec.weights.cols() != D)
        throw std::invalid_argument("reward: exponential weights must be a D x D matrix");
      // (x - t)' W (x - t) with x = shift + scale x~: target (t - shift) / scale, W scaled both sides.
      Eigen::MatrixXd W =
          spec.weights_normalised ? spec.weights : scale.asDiagonal() * spec.weights * scale.asDiagonal();
      W = 0.5 * (W + W.transpose());
      return std::make_unique<core::ExponentialReward>(W, ((spec.target - shift).array() / scale.array()).matrix(),
                                                       /*clamp_variance=*/true);
    }
    case RewardKind::kLinear: {
      if (spec.weights.size() != D) throw std::invalid_argument("reward: linear weights must have D entries");
      const Eigen::VectorXd w = Eigen::Map<const Eigen::VectorXd>(spec.weights.data(), D);
      return std::make_unique<core::LinearReward>(spec.weights_normalised ? w : scale.cwiseProduct(w));
    }
    case RewardKind::kCombined: {
      if (spec.parts.empty() || spec.parts.size() != spec.coefficients.size())
        throw std::invalid_argument("reward: a combined reward needs one coefficient per part");
      std::vector<std::unique_ptr<core::StateCost>> parts;
      for (const RewardSpec& part : spec.parts) parts.push_back(make_planning_reward(part, D, mean, std));
      return std::make_unique<core::CombinedReward>(std::move(parts), spec.coefficients);
    }
  }
  throw std::invalid_argument("reward: unknown kind");
}

double reward_offset(const RewardSpec& spec, const Eigen::VectorXd& mean, const Eigen::VectorXd& std) {
  if (mean.size() == 0) return 0.0;
  switch (spec.kind) {
    case RewardKind::kExponential: return 0.0;
    case RewardKind::kLinear: {
      const Eigen::VectorXd w = Eigen::Map<const Eigen::VectorXd>(spec.weights.data(), mean.size());
      // Raw weights w_raw = w / std when w is stated in planning units.
      return (spec.weights_normalised ? Eigen::VectorXd(w.cwiseQuotient(std)) : w).dot(mean);
    }
    case RewardKind::kCombined: {
      double offset = 0.0;
      for (std::size_t i = 0; i < spec.parts.size(); ++i)
        offset += spec.coefficients[i] * reward_offset(spec.parts[i], mean, std);
      return offset;
    }
  }
  return 0.0;
}

PlanningObjective::PlanningObjective(const core::GpPosterior& model, TrainableController& controller,
                                     const core::StateCost& reward, SafeRegion region,
                                     std::vector<InitialState> initial_states, int horizon, bool safe,
                                     core::PredictionNoise noise)
    : controller_(&controller),
      reward_(&reward),
      region_(std::move(region)),
      initial_states_(std::move(initial_states)),
      horizon_(horizon),
      safe_(safe),
      propagator_(model, controller.block(), core::PlantStructure::all_delta(controller.state_dim()), noise) {
  if (horizon < 1) throw std::invalid_argument("objective: the horizon must be at least 1");
  if (initial_states_.empty()) throw std::invalid_argument("objective: no initial state distribution");
  const Eigen::Index D = controller.state_dim();
  for (const InitialState& s : initial_states_)
    if (s.mean.size() != D || s.cov.rows() != D || s.cov.cols() != D)
      throw std::invalid_argument("objective: initial state mean/covariance must have the state dimension");
  for (std::size_t i = 0; i < initial_states_.size(); ++i)
    rollouts_.push_back(std::make_unique<core::Rollout>(propagator_));
}

Prediction PlanningObjective::evaluate(const Eigen::VectorXd& theta, bool with_gradient) {
  controller_->set_params(theta);
  const int H = horizon_;
  const bool risk_terms = !region_.empty();
  const double weight = 1.0 / static_cast<double>(initial_states_.size());
  Prediction out;
  if (with_gradient) out.gradient = Eigen::VectorXd::Zero(theta.size());
  for (std::size_t i = 0; i < initial_states_.size(); ++i) {
    core::Rollout& rollout = *rollouts_[i];
    rollout.forward(initial_states_[i].mean, initial_states_[i].cov, H, /*with_tapes=*/with_gradient);
    const Eigen::Index D = initial_states_[i].mean.size();
    std::vector<Eigen::VectorXd> dm(static_cast<std::size_t>(H + 1));
    std::vector<Eigen::MatrixXd> dS(static_cast<std::size_t>(H + 1));
    if (with_gradient) {
      for (int t = 0; t < H; ++t) {
        dm[static_cast<std::size_t>(t)] = Eigen::VectorXd::Zero(D);
        dS[static_cast<std::size_t>(t)] = Eigen::MatrixXd::Zero(D, D);
      }
    }
    // R is core's objective over t = 0..H-1, undiscounted; its adjoints carry this distribution's weight.
    const core::ObjectiveOptions return_sum{H, 1.0, core::ScoredSteps::kReference};
    const double R = core::score_rollout(rollout, *reward_, return_sum, weight, with_gradient ? &dm : nullptr,
                                         with_gradient ? &dS : nullptr)
                         .value;
    double Q = 1.0, error = 0.0;
    std::vector<double> q;
    if (risk_terms) {
      const bool q_gradient = with_gradient && safe_;
      std::vector<SafeMass> mass;
      for (int t = 0; t <= H; ++t) {
        mass.push_back(safe_mass(region_, rollout.mean(t), rollout.covariance(t), q_gradient));
        q.push_back(mass.back().value);
        Q *= q.back();
        error += mass.back().error;  // |dQ| <= sum_t |dq_t| since every factor is in [0, 1]
      }
      if (q_gradient) {
        // dQ/dq_t = prod_{s != t} q_s, from prefix and suffix products (no division by q_t).
        std::vector<double> suffix(static_cast<std::size_t>(H + 2), 1.0);
        for (int t = H; t >= 0; --t)
          suffix[static_cast<std::size_t>(t)] =
              suffix[static_cast<std::size_t>(t + 1)] * q[static_cast<std::size_t>(t)];
        double prefix = 1.0;
        for (int t = 0; t <= H; ++t) {
          const auto ut = static_cast<std::size_t>(t);
          const double scale = weight * xi_ * prefix * suffix[ut + 1];
          if (dm[ut].size() == 0) {
            dm[ut] = Eigen::VectorXd::Zero(D);
            dS[ut] = Eigen::MatrixXd::Zero(D, D);
          }
          dm[ut] += scale * mass[ut].d_mean;
          dS[ut] += scale * mass[ut].d_cov;
          prefix *= q[ut];
        }
      }
    }
    out.predicted_return += weight * R;
    out.objective += weight * (safe_ ? R + xi_ * Q : R);
    if (Q <= out.safe_probability) {
      out.safe_probability = Q;
      out.step_safe_probability = q;
      out.risk_error = error;
    }
    if (with_gradient) out.gradient += rollout.backward(dm, dS).dparams;
  }
  out.risk = 1.0 - out.safe_probability;
  return out;
}

}  // namespace safepilco::learn
