// MATLAB conCat(con, gSin): an unsquashed controller followed by u = max_u .* sin(v). Same
// parameters as the inner controller.
#ifndef SAFEPILCO_CORE_SQUASHED_POLICY_BLOCK_H_
#define SAFEPILCO_CORE_SQUASHED_POLICY_BLOCK_H_

#include <memory>

#include "safepilco/core/policy_block.h"

namespace safepilco::core {

class SquashedPolicyBlock final : public PolicyBlock {
 public:
  SquashedPolicyBlock(std::unique_ptr<PolicyBlock> inner, Eigen::VectorXd max_u);

  const PolicyBlock& inner() const { return *inner_; }
  const Eigen::VectorXd& max_u() const { return max_u_; }

  Eigen::Index input_dim() const override { return inner_->input_dim(); }
  Eigen::Index control_dim() const override { return inner_->control_dim(); }
  Eigen::Index num_params() const override { return inner_->num_params(); }
  Eigen::VectorXd params() const override { return inner_->params(); }
  void set_params(const Eigen::VectorXd& p) override { inner_->set_params(p); }
  Eigen::VectorXd action(const Eigen::VectorXd& x) const override;
  std::unique_ptr<PolicyTape> make_tape() const override;
  ControlMoments moments(const Eigen::VectorXd& m, const Eigen::MatrixXd& s, PolicyTape* tape) const override;
  void backward(const PolicyTape& tape, const ControlMoments& adjoint, Eigen::Ref<Eigen::VectorXd> dm,
                Eigen::Ref<Eigen::MatrixXd> ds, Eigen::Ref<Eigen::VectorXd> dparams) const override;
  std::unique_ptr<PolicyBlock> clone() const override;

 private:
  std::unique_ptr<PolicyBlock> inner_;
  Eigen::VectorXd max_u_;
};

}  // namespace safepilco::core

#endif  // SAFEPILCO_CORE_SQUASHED_POLICY_BLOCK_H_
