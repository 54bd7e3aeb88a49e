#include <cmath>
#include <limits>

#include "embedded_models.h"
#include "mujoco_model.h"
#include "safepilco/envs/mujoco_tasks.h"

namespace safepilco::envs {

InvertedDoublePendulum::InvertedDoublePendulum()
    : MujocoEnv("inverted_double_pendulum.xml", models::kInvertedDoublePendulumXml, 5, 11) {}

void InvertedDoublePendulum::reset_model() {
  const Eigen::VectorXd qpos = uniform_noise(nq(), 0.1);
  const Eigen::VectorXd qvel = 0.1 * rng().normal_vector(nv());
  set_state(qpos, qvel);
}

Eigen::Vector3d InvertedDoublePendulum::tip() const { return sim().site_position("tip"); }

Eigen::VectorXd InvertedDoublePendulum::observation() const {
  const Eigen::VectorXd q = qpos();
  Eigen::VectorXd obs(11);
  obs << q[0], std::sin(q[1]), std::sin(q[2]), std::cos(q[1]), std::cos(q[2]), qvel().cwiseMax(-10.0).cwiseMin(10.0),
      sim().qfrc_constraint().cwiseMax(-10.0).cwiseMin(10.0);
  return obs;
}

StepResult InvertedDoublePendulum::step(const Eigen::VectorXd& action) {
  simulate(action);
  const Eigen::Vector3d tip_position = tip();
  const Eigen::VectorXd v = qvel();
  const double distance_penalty =
      0.01 * tip_position.x() * tip_position.x() + (tip_position.z() - 2.0) * (tip_position.z() - 2.0);
  const double velocity_penalty = 1e-3 * v[1] * v[1] + 5e-3 * v[2] * v[2];
  StepResult result;
  result.observation = observation();
  result.reward = 10.0 - distance_penalty - velocity_penalty;
  result.terminated = tip_position.z() <= 1.0;
  return result;
}

DoublePendulumTask::DoublePendulumTask() = default;

Eigen::VectorXd DoublePendulumTask::state_from_observation(const Eigen::VectorXd& obs) {
  Eigen::VectorXd state(6);
  state << obs[0], std::atan2(obs[1], obs[3]), std::atan2(obs[2], obs[4]), obs[5], obs[6], obs[7];
  return state;
}

bool DoublePendulumTask::wrapper_terminates(const Eigen::VectorXd& obs) {
  return std::abs(obs[0]) > 0.9 || (obs.tail<3>().array().abs() > 0.15).any();
}

Eigen::VectorXd DoublePendulumTask::reset(std::optional<std::uint64_t> seed) {
  return state_from_observation(inner_.reset(seed));
}

StepResult DoublePendulumTask::step(const Eigen::VectorXd& action) {
  StepResult result = inner_.step(action);
  result.terminated = result.terminated || wrapper_terminates(result.observation);
  result.observation = state_from_observation(result.observation);
  return result;
}

Box DoublePendulumTask::observation_space() const {
  Eigen::VectorXd high(6);
  // The cart may overshoot the soft rail limit; angles are wrapped, rates clipped by gym.
  high << std::numeric_limits<double>::infinity(), M_PI, M_PI, 10.0, 10.0, 10.0;
  return {-high, high};
}

}  // namespace safepilco::envs
