// The MuJoCo tasks (gym's InvertedPendulum, InvertedDoublePendulum and Swimmer, environments.md
// sections 4-7) on libmujoco 2.2.2, with our own MJCF files (host_tools/envs/models) compiled
// into the library, and the paper's wrappers around the last two.
#ifndef SAFEPILCO_ENVS_MUJOCO_TASKS_H_
#define SAFEPILCO_ENVS_MUJOCO_TASKS_H_

#include <memory>

#include "safepilco/envs/env.h"
#include "safepilco/envs/random.h"

namespace safepilco::envs {

class MujocoModel;

// gym's mujoco_env semantics: ctrl is set once per env step and held for frame_skip physics
// steps; out-of-range actions are clamped by MuJoCo (every actuator is ctrllimited).
class MujocoEnv : public Env {
 public:
  ~MujocoEnv() override;
  Eigen::VectorXd reset(std::optional<std::uint64_t> seed = std::nullopt) override;
  Box observation_space() const override;  // unbounded
  Box action_space() const override;       // the actuators' ctrlrange
  // gym's set_state: mj_resetData, these qpos/qvel, mj_forward. Starts an episode.
  void set_state(const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel);
  Eigen::VectorXd qpos() const;
  Eigen::VectorXd qvel() const;
  double dt() const;  // timestep * frame_skip
  int frame_skip() const { return frame_skip_; }
  virtual Eigen::VectorXd observation() const = 0;

 protected:
  MujocoEnv(const char* file_name, const char* xml, int frame_skip, Eigen::Index observation_dim);
  // Draws the initial qpos/qvel around the model defaults (zeros) and calls set_state.
  virtual void reset_model() = 0;
  // check_action, check_started, then ctrl = action for frame_skip physics steps.
  void simulate(const Eigen::VectorXd& action);
  const MujocoModel& sim() const { return *sim_; }
  Rng& rng() { return rng_; }
  Eigen::VectorXd uniform_noise(Eigen::Index n, double scale);  // n draws of U(-scale, scale)
  Eigen::Index nq() const;
  Eigen::Index nv() const;

 private:
  std::unique_ptr<MujocoModel> sim_;
  int frame_skip_;
  Eigen::Index observation_dim_;
  Rng rng_;
  bool started_ = false;
};

// Observation [x, theta, x_dot, theta_dot]; reward +1 per step; terminated when |theta| > 0.2
// or the state is not finite. Reset: qpos, qvel + U(-0.01, 0.01). Actuator clamped to +-3.
class InvertedPendulum final : public MujocoEnv {
 public:
  InvertedPendulum();
  StepResult step(const Eigen::VectorXd& action) override;
  std::string name() const override { return "inverted-pendulum"; }
  Eigen::VectorXd observation() const override;

 private:
  void reset_model() override;
};

// gym's 11-D observation [x, sin q1, sin q2, cos q1, cos q2, clip(qvel, 10), clip(qfrc_constraint,
// 10)]; reward 10 - (0.01 x_tip^2 + (z_tip - 2)^2) - (1e-3 w1^2 + 5e-3 w2^2); terminated when
// z_tip <= 1. Reset: qpos + U(-0.1, 0.1), qvel + 0.1 N(0, 1).
class InvertedDoublePendulum final : public MujocoEnv {
 public:
  InvertedDoublePendulum();
  StepResult step(const Eigen::VectorXd& action) override;
  std::string name() const override { return "InvertedDoublePendulum-v2"; }
  Eigen::VectorXd observation() const override;
  Eigen::Vector3d tip() const;

 private:
  void reset_model() override;
};

// The paper's DoublePendWrapper: state [x, theta1, theta2, x_dot, w1, w2] with the angles
// atan2(sin, cos) of gym's observation (velocities as clipped there); additionally terminated
// when |x| > 0.9 or any clipped constraint-force entry exceeds 0.15 (the reference's test,
// which removes the non-smooth contacts with the rail ends).
class DoublePendulumTask final : public Env {
 public:
  DoublePendulumTask();
  Eigen::VectorXd reset(std::optional<std::uint64_t> seed = std::nullopt) override;
  StepResult step(const Eigen::VectorXd& action) override;
  Box observation_space() const override;
  Box action_space() const override { return inner_.action_space(); }
  std::string name() const override { return "double-pendulum"; }
  InvertedDoublePendulum& inner() { return inner_; }
  static Eigen::VectorXd state_from_observation(const Eigen::VectorXd& gym_observation);
  static bool wrapper_terminates(const Eigen::VectorXd& gym_observation);

 private:
  InvertedDoublePendulum inner_;
};

// Observation [body angle, joint1, joint2, x_dot, y_dot, body w, joint1 w, joint2 w]; reward
// (x_after - x_before) / dt - 1e-4 |a|^2; never terminates. Reset: qpos, qvel + U(-0.1, 0.1).
class Swimmer final : public MujocoEnv {
 public:
  Swimmer();
  StepResult step(const Eigen::VectorXd& action) override;
  std::string name() const override { return "swimmer"; }
  Eigen::VectorXd observation() const override;

 private:
  void reset_model() override;
};

// The safe-swimmer task (the reference's SwimmerWrapper): state [x_acc, swimmer observation]
// where x_acc accumulates reward / 10 every env step (0 at reset), a pseudo x-position that makes
// the reward a function of the observed state.
class SafeSwimmer final : public Env {
 public:
  Eigen::VectorXd reset(std::optional<std::uint64_t> seed = std::nullopt) override;
  StepResult step(const Eigen::VectorXd& action) override;
  Box observation_space() const override;
  Box action_space() const override { return inner_.action_space(); }
  std::string name() const override { return "safe-swimmer"; }
  Swimmer& inner() { return inner_; }
  double accumulated_reward() const { return x_acc_; }

 private:
  Swimmer inner_;
  double x_acc_ = 0.0;
};

}  // namespace safepilco::envs

#endif  // SAFEPILCO_ENVS_MUJOCO_TASKS_H_
