#include "mujoco_model.h"

#include <cstring>
#include <memory>
#include <stdexcept>

namespace safepilco::envs {
namespace {

struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

mjModel* compile(const std::string& file_name, const std::string& xml) {
  // mjVFS holds fixed arrays of names (hundreds of kB): keep it off the stack.
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), file_name.c_str(), static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("MuJoCo: cannot create the in-memory file " + file_name);
  }
  const int index = mj_findFileVFS(vfs.get(), file_name.c_str());
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* model = mj_loadXML(file_name.c_str(), vfs.get(), error, sizeof(error));
  if (model == nullptr) {
    throw std::runtime_error("MuJoCo: cannot load " + file_name + ": " + error);
  }
  return model;
}

}  // namespace

MujocoModel::MujocoModel(const std::string& file_name, const std::string& xml)
    : model_(compile(file_name, xml)), data_(mj_makeData(model_)) {
  if (data_ == nullptr) {
    mj_deleteModel(model_);
    throw std::runtime_error("MuJoCo: cannot allocate data for " + file_name);
  }
}

MujocoModel::~MujocoModel() {
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

void MujocoModel::reset_to(const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel) {
  mj_resetData(model_, data_);
  Eigen::Map<Eigen::VectorXd>(data_->qpos, model_->nq) = qpos;
  Eigen::Map<Eigen::VectorXd>(data_->qvel, model_->nv) = qvel;
  mj_forward(model_, data_);
}

void MujocoModel::simulate(const Eigen::VectorXd& ctrl, int frame_skip) {
  Eigen::Map<Eigen::VectorXd>(data_->ctrl, model_->nu) = ctrl;
  for (int i = 0; i < frame_skip; ++i) mj_step(model_, data_);
}

Eigen::VectorXd MujocoModel::qpos() const { return Eigen::Map<const Eigen::VectorXd>(data_->qpos, model_->nq); }

Eigen::VectorXd MujocoModel::qvel() const { return Eigen::Map<const Eigen::VectorXd>(data_->qvel, model_->nv); }

Eigen::VectorXd MujocoModel::qfrc_constraint() const {
  return Eigen::Map<const Eigen::VectorXd>(data_->qfrc_constraint, model_->nv);
}

Eigen::Vector3d MujocoModel::site_position(const char* site) const {
  const int id = mj_name2id(model_, mjOBJ_SITE, site);
  if (id < 0) throw std::logic_error(std::string("MuJoCo model has no site ") + site);
  return Eigen::Map<const Eigen::Vector3d>(data_->site_xpos + 3 * id);
}

Eigen::VectorXd MujocoModel::ctrl_low() const {
  Eigen::VectorXd low(model_->nu);
  for (int i = 0; i < model_->nu; ++i) low[i] = model_->actuator_ctrlrange[2 * i];
  return low;
}

Eigen::VectorXd MujocoModel::ctrl_high() const {
  Eigen::VectorXd high(model_->nu);
  for (int i = 0; i < model_->nu; ++i) high[i] = model_->actuator_ctrlrange[2 * i + 1];
  return high;
}

}  // namespace safepilco::envs
