// MountainCarContinuous-v0 (gym 0.15-0.26 dynamics, environments.md section 2).
#ifndef SAFEPILCO_ENVS_MOUNTAIN_CAR_H_
#define SAFEPILCO_ENVS_MOUNTAIN_CAR_H_

#include "safepilco/envs/env.h"
#include "safepilco/envs/random.h"

namespace safepilco::envs {

class MountainCar final : public Env {
 public:
  static constexpr double kMinPosition = -1.2;
  static constexpr double kMaxPosition = 0.6;
  static constexpr double kMaxSpeed = 0.07;
  static constexpr double kGoalPosition = 0.45;
  static constexpr double kGoalVelocity = 0.0;
  static constexpr double kPower = 0.0015;

  // Reset: position ~ U(-0.6, -0.4), velocity 0.
  Eigen::VectorXd reset(std::optional<std::uint64_t> seed = std::nullopt) override;
  // Reward: +100 on reaching the goal, minus 0.1 a^2 of the raw (unclipped) action.
  StepResult step(const Eigen::VectorXd& action) override;
  Box observation_space() const override;
  Box action_space() const override;
  std::string name() const override { return "mountain-car"; }
  // Observation = state = [position, velocity].
  const Eigen::Vector2d& state() const { return state_; }
  void set_state(const Eigen::Vector2d& state);

 private:
  Rng rng_;
  Eigen::Vector2d state_ = Eigen::Vector2d::Zero();
  bool started_ = false;
};

}  // namespace safepilco::envs

#endif  // SAFEPILCO_ENVS_MOUNTAIN_CAR_H_
