#include "safepilco/envs/linear_cars.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace safepilco::envs {

Eigen::VectorXd LinearCars::reset(std::optional<std::uint64_t> seed) {
  if (seed) rng_.seed(*seed);
  state_ = Eigen::Vector4d(-6.0, 1.0, -5.0, 1.0);
  for (int i = 0; i < 4; ++i) state_[i] += 0.03 * rng_.normal();
  started_ = true;
  return state_;
}

void LinearCars::set_state(const Eigen::Vector4d& state) {
  state_ = state;
  started_ = true;
}

StepResult LinearCars::step(const Eigen::VectorXd& action) {
  check_action(name(), action_space(), action);
  check_started(name(), started_);
  const double u = std::clamp(action[0], -kMaxAction, kMaxAction);
  // s' = (I + A) s + B u with A = [[0, dt, 0, 0], [0, -b dt / M, 0, 0], [0, 0, 0, dt], 0],
  // B = [0, dt / M, 0, 0]^T.
  const Eigen::Vector4d s = state_;
  state_[0] = s[0] + kDt * s[1];
  state_[1] = (1.0 - kFriction * kDt / kMass) * s[1] + kDt / kMass * u;
  state_[2] = s[2] + kDt * s[3];
  state_[3] = s[3];

  StepResult result;
  result.observation = state_;
  result.reward = state_[0] < 0.0 ? -1.0 : 1.0;
  return result;
}

bool LinearCars::collision(const Eigen::VectorXd& state) {
  return std::abs(state[0]) < 1.0 && std::abs(state[2]) < 1.0;
}

Box LinearCars::observation_space() const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  return {Eigen::Vector4d::Constant(-kInf), Eigen::Vector4d::Constant(kInf)};
}

Box LinearCars::action_space() const {
  return {Eigen::VectorXd::Constant(1, -kMaxAction), Eigen::VectorXd::Constant(1, kMaxAction)};
}

}  // namespace safepilco::envs
