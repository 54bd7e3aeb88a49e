// Owns an mjModel/mjData pair compiled from MJCF text held in memory (our embedded model
// files), loaded through MuJoCo 2.2's virtual file system.
#ifndef SAFEPILCO_ENVS_SRC_MUJOCO_MODEL_H_
#define SAFEPILCO_ENVS_SRC_MUJOCO_MODEL_H_

#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <string>

namespace safepilco::envs {

class MujocoModel {
 public:
  // Throws std::runtime_error with MuJoCo's message if the XML does not compile.
  MujocoModel(const std::string& file_name, const std::string& xml);
  ~MujocoModel();
  MujocoModel(const MujocoModel&) = delete;
  MujocoModel& operator=(const MujocoModel&) = delete;

  const mjModel* model() const { return model_; }
  mjData* data() { return data_; }
  const mjData* data() const { return data_; }

  // mj_resetData, then the given state and mj_forward (gym's set_state).
  void reset_to(const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel);
  // Sets ctrl once and calls mj_step `frame_skip` times (gym's do_simulation).
  void simulate(const Eigen::VectorXd& ctrl, int frame_skip);

  Eigen::VectorXd qpos() const;
  Eigen::VectorXd qvel() const;
  Eigen::VectorXd qfrc_constraint() const;
  Eigen::Vector3d site_position(const char* site) const;
  Eigen::VectorXd ctrl_low() const;
  Eigen::VectorXd ctrl_high() const;

 private:
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
};

}  // namespace safepilco::envs

#endif  // SAFEPILCO_ENVS_SRC_MUJOCO_MODEL_H_
