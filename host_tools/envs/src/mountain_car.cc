#include "safepilco/envs/mountain_car.h"

#include <algorithm>
#include <cmath>

namespace safepilco::envs {

Eigen::VectorXd MountainCar::reset(std::optional<std::uint64_t> seed) {
  if (seed) rng_.seed(*seed);
  state_ = {rng_.uniform(-0.6, -0.4), 0.0};
  started_ = true;
  return state_;
}

void MountainCar::set_state(const Eigen::Vector2d& state) {
  state_ = state;
  started_ = true;
}

StepResult MountainCar::step(const Eigen::VectorXd& action) {
  check_action(name(), action_space(), action);
  check_started(name(), started_);
  const double force = std::clamp(action[0], -1.0, 1.0);
  double position = state_[0];
  double velocity = state_[1];
  velocity += force * kPower - 0.0025 * std::cos(3.0 * position);
  velocity = std::clamp(velocity, -kMaxSpeed, kMaxSpeed);
  position += velocity;
  position = std::clamp(position, kMinPosition, kMaxPosition);
  if (position == kMinPosition && velocity < 0.0) velocity = 0.0;  // inelastic left wall
  state_ = {position, velocity};

  StepResult result;
  result.observation = state_;
  result.terminated = position >= kGoalPosition && velocity >= kGoalVelocity;
  result.reward = (result.terminated ? 100.0 : 0.0) - 0.1 * action[0] * action[0];
  return result;
}

Box MountainCar::observation_space() const {
  return {Eigen::Vector2d(kMinPosition, -kMaxSpeed), Eigen::Vector2d(kMaxPosition, kMaxSpeed)};
}

Box MountainCar::action_space() const {
  return {Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0)};
}

}  // namespace safepilco::envs
