// MATLAB conlin: u = W x + b (unsquashed). Parameters [b; W(:)].
#ifndef SAFEPILCO_CORE_LINEAR_CONTROLLER_H_
#define SAFEPILCO_CORE_LINEAR_CONTROLLER_H_

#include "safepilco/core/controller.h"

namespace safepilco::core {

class LinearController final : public Controller {
 public:
  LinearController(Eigen::MatrixXd W, Eigen::VectorXd b);  // W: U x d, b: U

  const Eigen::MatrixXd& W() const { return W_; }
  const Eigen::VectorXd& b() const { return b_; }

  Eigen::Index input_dim() const override { return W_.cols(); }
  Eigen::Index control_dim() const override { return W_.rows(); }
  Eigen::Index num_params() const override { return W_.size() + b_.size(); }
  Eigen::VectorXd params() const override;
  void set_params(const Eigen::VectorXd& p) override;
  Eigen::VectorXd action(const Eigen::VectorXd& x) const override;
  std::unique_ptr<ControllerTape> make_tape() const override;
  ControlMoments moments(const Eigen::VectorXd& m, const Eigen::MatrixXd& s, ControllerTape* tape) const override;
  void backward(const ControllerTape& tape, const ControlMoments& adjoint, Eigen::Ref<Eigen::VectorXd> dm,
                Eigen::Ref<Eigen::MatrixXd> ds, Eigen::Ref<Eigen::VectorXd> dparams) const override;
  std::unique_ptr<Controller> clone() const override;

 private:
  Eigen::MatrixXd W_;
  Eigen::VectorXd b_;
};

}  // namespace safepilco::core

#endif  // SAFEPILCO_CORE_LINEAR_CONTROLLER_H_
