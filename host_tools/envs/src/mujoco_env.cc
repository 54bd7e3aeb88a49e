#include <limits>

#include "mujoco_model.h"
#include "safepilco/envs/mujoco_tasks.h"

namespace safepilco::envs {

MujocoEnv::MujocoEnv(const char* file_name, const char* xml, int frame_skip, Eigen::Index observation_dim)
    : sim_(std::make_unique<MujocoModel>(file_name, xml)), frame_skip_(frame_skip), observation_dim_(observation_dim) {}

MujocoEnv::~MujocoEnv() = default;

Eigen::VectorXd MujocoEnv::reset(std::optional<std::uint64_t> seed) {
  if (seed) rng_.seed(*seed);
  reset_model();
  return observation();
}

void MujocoEnv::set_state(const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel) {
  if (qpos.size() != nq() || qvel.size() != nv()) {
    throw std::invalid_argument(name() + ": set_state needs qpos of size " + std::to_string(nq()) +
                                " and qvel of size " + std::to_string(nv()));
  }
  sim_->reset_to(qpos, qvel);
  started_ = true;
}

void MujocoEnv::simulate(const Eigen::VectorXd& action) {
  check_action(name(), action_space(), action);
  check_started(name(), started_);
  sim_->simulate(action, frame_skip_);
}

Eigen::VectorXd MujocoEnv::uniform_noise(Eigen::Index n, double scale) {
  return rng_.uniform_vector(Eigen::VectorXd::Constant(n, -scale), Eigen::VectorXd::Constant(n, scale));
}

Eigen::VectorXd MujocoEnv::qpos() const { return sim_->qpos(); }
Eigen::VectorXd MujocoEnv::qvel() const { return sim_->qvel(); }
Eigen::Index MujocoEnv::nq() const { return sim_->model()->nq; }
Eigen::Index MujocoEnv::nv() const { return sim_->model()->nv; }
double MujocoEnv::dt() const { return sim_->model()->opt.timestep * frame_skip_; }

Box MujocoEnv::observation_space() const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  return {Eigen::VectorXd::Constant(observation_dim_, -kInf), Eigen::VectorXd::Constant(observation_dim_, kInf)};
}

Box MujocoEnv::action_space() const { return {sim_->ctrl_low(), sim_->ctrl_high()}; }

}  // namespace safepilco::envs
