#include <limits>

#include "embedded_models.h"
#include "mujoco_model.h"
#include "safepilco/envs/mujoco_tasks.h"

namespace safepilco::envs {

Swimmer::Swimmer() : MujocoEnv("swimmer.xml", models::kSwimmerXml, 4, 8) {}

void Swimmer::reset_model() {
  const Eigen::VectorXd qpos = uniform_noise(nq(), 0.1);
  set_state(qpos, uniform_noise(nv(), 0.1));
}

Eigen::VectorXd Swimmer::observation() const {
  Eigen::VectorXd obs(8);
  obs << qpos().tail(3), qvel();
  return obs;
}

StepResult Swimmer::step(const Eigen::VectorXd& action) {
  const double x_before = qpos()[0];
  simulate(action);
  const double x_after = qpos()[0];
  StepResult result;
  result.observation = observation();
  result.reward = (x_after - x_before) / dt() - 1e-4 * action.squaredNorm();
  return result;
}

Eigen::VectorXd SafeSwimmer::reset(std::optional<std::uint64_t> seed) {
  Eigen::VectorXd obs = inner_.reset(seed);
  x_acc_ = 0.0;
  Eigen::VectorXd state(9);
  state << x_acc_, obs;
  return state;
}

StepResult SafeSwimmer::step(const Eigen::VectorXd& action) {
  StepResult result = inner_.step(action);
  x_acc_ += result.reward / 10.0;
  Eigen::VectorXd state(9);
  state << x_acc_, result.observation;
  result.observation = state;
  return result;
}

Box SafeSwimmer::observation_space() const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  return {Eigen::VectorXd::Constant(9, -kInf), Eigen::VectorXd::Constant(9, kInf)};
}

}  // namespace safepilco::envs
