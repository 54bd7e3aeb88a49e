#include <cmath>

#include "embedded_models.h"
#include "mujoco_model.h"
#include "safepilco/envs/mujoco_tasks.h"

namespace safepilco::envs {

InvertedPendulum::InvertedPendulum() : MujocoEnv("inverted_pendulum.xml", models::kInvertedPendulumXml, 2, 4) {}

void InvertedPendulum::reset_model() {
  const Eigen::VectorXd qpos = uniform_noise(nq(), 0.01);
  set_state(qpos, uniform_noise(nv(), 0.01));
}

Eigen::VectorXd InvertedPendulum::observation() const {
  Eigen::VectorXd obs(4);
  obs << qpos(), qvel();
  return obs;
}

StepResult InvertedPendulum::step(const Eigen::VectorXd& action) {
  simulate(action);
  StepResult result;
  result.observation = observation();
  result.reward = 1.0;
  result.terminated = !(result.observation.allFinite() && std::abs(result.observation[1]) <= 0.2);
  return result;
}

}  // namespace safepilco::envs
