// Pendulum-v0 (gym <= 0.20 dynamics, environments.md section 3) with either gym's uniform
// reset or the paper's swing-up reset (the reference's myPendulum: hanging down, nearly still).
#ifndef SAFEPILCO_ENVS_PENDULUM_H_
#define SAFEPILCO_ENVS_PENDULUM_H_

#include "safepilco/envs/env.h"
#include "safepilco/envs/random.h"

namespace safepilco::envs {

class Pendulum final : public Env {
 public:
  enum class Reset {
    kSwingUp,  // theta = -pi + U(0, 0.01 pi), theta_dot = U(0, 0.01)   (myPendulum)
    kUniform,  // theta ~ U(-pi, pi), theta_dot ~ U(-1, 1)                (Pendulum-v0)
  };
  static constexpr double kMaxSpeed = 8.0;
  static constexpr double kMaxTorque = 2.0;
  static constexpr double kDt = 0.05;
  static constexpr double kGravity = 10.0;
  static constexpr double kMass = 1.0;
  static constexpr double kLength = 1.0;

  explicit Pendulum(Reset reset_mode = Reset::kSwingUp) : reset_mode_(reset_mode) {}
  // Observation [cos theta, sin theta, theta_dot], theta = 0 upright.
  Eigen::VectorXd reset(std::optional<std::uint64_t> seed = std::nullopt) override;
  // Reward -(angle_normalize(theta)^2 + 0.1 theta_dot^2 + 0.001 u^2) of the state before the
  // step; never terminates.
  StepResult step(const Eigen::VectorXd& action) override;
  Box observation_space() const override;
  Box action_space() const override;
  std::string name() const override { return reset_mode_ == Reset::kSwingUp ? "pendulum-swingup" : "Pendulum-v0"; }
  // State [theta, theta_dot]; theta is never wrapped (as in gym v0).
  const Eigen::Vector2d& state() const { return state_; }
  void set_state(const Eigen::Vector2d& state);
  Eigen::VectorXd observation() const;

 private:
  Reset reset_mode_;
  Rng rng_;
  Eigen::Vector2d state_ = Eigen::Vector2d::Zero();
  bool started_ = false;
};

// ((x + pi) mod 2 pi) - pi with Python's sign convention for mod: the result is in [-pi, pi).
double angle_normalize(double x);

}  // namespace safepilco::envs

#endif  // SAFEPILCO_ENVS_PENDULUM_H_
