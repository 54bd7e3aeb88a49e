#include "safepilco/envs/pendulum.h"

#include <algorithm>
#include <cmath>

namespace safepilco::envs {

double angle_normalize(double x) {
  constexpr double kTwoPi = 2.0 * M_PI;
  double r = std::fmod(x + M_PI, kTwoPi);
  if (r < 0.0) r += kTwoPi;
  return r - M_PI;
}

Eigen::VectorXd Pendulum::reset(std::optional<std::uint64_t> seed) {
  if (seed) rng_.seed(*seed);
  if (reset_mode_ == Reset::kSwingUp) {
    const double theta = -M_PI + rng_.uniform(0.0, 0.01 * M_PI);
    const double theta_dot = rng_.uniform(0.0, 0.01);
    state_ = {theta, theta_dot};
  } else {
    const double theta = rng_.uniform(-M_PI, M_PI);
    const double theta_dot = rng_.uniform(-1.0, 1.0);
    state_ = {theta, theta_dot};
  }
  started_ = true;
  return observation();
}

void Pendulum::set_state(const Eigen::Vector2d& state) {
  state_ = state;
  started_ = true;
}

Eigen::VectorXd Pendulum::observation() const {
  return Eigen::Vector3d(std::cos(state_[0]), std::sin(state_[0]), state_[1]);
}

StepResult Pendulum::step(const Eigen::VectorXd& action) {
  check_action(name(), action_space(), action);
  check_started(name(), started_);
  const double theta = state_[0];
  const double theta_dot = state_[1];
  const double u = std::clamp(action[0], -kMaxTorque, kMaxTorque);
  const double wrapped = angle_normalize(theta);
  const double cost = wrapped * wrapped + 0.1 * theta_dot * theta_dot + 0.001 * u * u;

  // v0 order: the position update uses the unclipped velocity, then the velocity is clipped.
  double new_theta_dot =
      theta_dot +
      (-3.0 * kGravity / (2.0 * kLength) * std::sin(theta + M_PI) + 3.0 / (kMass * kLength * kLength) * u) * kDt;
  const double new_theta = theta + new_theta_dot * kDt;
  new_theta_dot = std::clamp(new_theta_dot, -kMaxSpeed, kMaxSpeed);
  state_ = {new_theta, new_theta_dot};

  StepResult result;
  result.observation = observation();
  result.reward = -cost;
  return result;
}

Box Pendulum::observation_space() const {
  return {Eigen::Vector3d(-1.0, -1.0, -kMaxSpeed), Eigen::Vector3d(1.0, 1.0, kMaxSpeed)};
}

Box Pendulum::action_space() const {
  return {Eigen::VectorXd::Constant(1, -kMaxTorque), Eigen::VectorXd::Constant(1, kMaxTorque)};
}

}  // namespace safepilco::envs
