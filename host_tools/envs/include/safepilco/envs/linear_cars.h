// LinearCars / SafeCars (environments.md section 9.1): two cars approach a junction at the
// origin on perpendicular roads; car 1 brakes or accelerates, car 2 coasts.
#ifndef SAFEPILCO_ENVS_LINEAR_CARS_H_
#define SAFEPILCO_ENVS_LINEAR_CARS_H_

#include "safepilco/envs/env.h"
#include "safepilco/envs/random.h"

namespace safepilco::envs {

class LinearCars final : public Env {
 public:
  static constexpr double kMass = 1.0;
  static constexpr double kFriction = 0.001;  // b
  static constexpr double kDt = 0.5;
  static constexpr double kMaxAction = 0.4;

  // State [x1, v1, x2, v2] = [-6, 1, -5, 1] + 0.03 N(0, I).
  Eigen::VectorXd reset(std::optional<std::uint64_t> seed = std::nullopt) override;
  // s' = (I + A) s + B u (explicit Euler, no process noise); the action is clipped to +-0.4
  // (the actuator range; the reference never exceeds it). Reward +1 if x1 >= 0 after the
  // step, else -1; never terminates.
  StepResult step(const Eigen::VectorXd& action) override;
  Box observation_space() const override;
  Box action_space() const override;
  std::string name() const override { return "safe-cars"; }
  const Eigen::Vector4d& state() const { return state_; }
  void set_state(const Eigen::Vector4d& state);
  // The unsafe set: both cars within 1 m of the crossing.
  static bool collision(const Eigen::VectorXd& state);

 private:
  Rng rng_;
  Eigen::Vector4d state_ = Eigen::Vector4d::Zero();
  bool started_ = false;
};

}  // namespace safepilco::envs

#endif  // SAFEPILCO_ENVS_LINEAR_CARS_H_
