// MATLAB conlin: u = W x + b (unsquashed). Parameters [b; W(:)].
#ifndef SAFEPILCO_CORE_LINEAR_POLICY_BLOCK_H_
#define SAFEPILCO_CORE_LINEAR_POLICY_BLOCK_H_

#include "safepilco/core/policy_block.h"

namespace safepilco::core {

class LinearPolicyBlock final : public PolicyBlock {
 public:
  LinearPolicyBlock(Eigen::MatrixXd W, Eigen::VectorXd b);  // W: U x d, b: U

  const Eigen::MatrixXd& W() const { return W_; }
  const Eigen::VectorXd& b() const { return b_; }

  Eigen::Index input_dim() const override { return W_.cols(); }
  Eigen::Index control_dim() const override { return W_.rows(); }
  Eigen::Index num_params() const override { return W_.size() + b_.size(); }
  Eigen::VectorXd params() const override;
  void set_params(const Eigen::VectorXd& p) override;
  Eigen::VectorXd action(const Eigen::VectorXd& x) const override;
  std::unique_ptr<PolicyTape> make_tape() const override;
  ControlMoments moments(const Eigen::VectorXd& m, const Eigen::MatrixXd& s, PolicyTape* tape) const override;
  void backward(const PolicyTape& tape, const ControlMoments& adjoint, Eigen::Ref<Eigen::VectorXd> dm,
                Eigen::Ref<Eigen::MatrixXd> ds, Eigen::Ref<Eigen::VectorXd> dparams) const override;
  std::unique_ptr<PolicyBlock> clone() const override;

 private:
  Eigen::MatrixXd W_;
  Eigen::VectorXd b_;
};

}  // namespace safepilco::core

#endif  // SAFEPILCO_CORE_LINEAR_POLICY_BLOCK_H_
