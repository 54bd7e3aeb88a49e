// MATLAB congp: the RBF network as the posterior mean of a GP with signal std 1 and noise std
// 0.01 (K = exp(-maha/2) + 1e-4 I), moments by gp2 (unsquashed). Parameters in MATLAB
// unwrap order [hyp(:); inputs(:); targets(:)], hyp (d+2) x U whose rows d+1, d+2 are fixed
// (log 1, log 0.01): their gradient is zero and set_params ignores them.
#ifndef SAFEPILCO_CORE_RBF_POLICY_BLOCK_H_
#define SAFEPILCO_CORE_RBF_POLICY_BLOCK_H_

#include "safepilco/core/policy_block.h"
#include "safepilco/core/gp_posterior.h"
#include "safepilco/core/moment_matching.h"

namespace safepilco::core {

class RbfPolicyBlock final : public PolicyBlock {
 public:
  // centres N x d, pseudo_targets N x U, log_lengthscales d x U.
  RbfPolicyBlock(Eigen::MatrixXd centres, Eigen::MatrixXd pseudo_targets, Eigen::MatrixXd log_lengthscales);
  RbfPolicyBlock(const RbfPolicyBlock& other);
  RbfPolicyBlock& operator=(const RbfPolicyBlock& other);

  const GpPosterior& posterior() const { return gp_; }

  Eigen::Index input_dim() const override { return gp_.inputs.cols(); }
  Eigen::Index control_dim() const override { return targets_.cols(); }
  Eigen::Index num_params() const override;
  Eigen::VectorXd params() const override;
  void set_params(const Eigen::VectorXd& p) override;
  Eigen::VectorXd action(const Eigen::VectorXd& x) const override;
  std::unique_ptr<PolicyTape> make_tape() const override;
  ControlMoments moments(const Eigen::VectorXd& m, const Eigen::MatrixXd& s, PolicyTape* tape) const override;
  void backward(const PolicyTape& tape, const ControlMoments& adjoint, Eigen::Ref<Eigen::VectorXd> dm,
                Eigen::Ref<Eigen::MatrixXd> ds, Eigen::Ref<Eigen::VectorXd> dparams) const override;
  std::unique_ptr<PolicyBlock> clone() const override;

 private:
  void refactorise();

  Eigen::MatrixXd targets_;
  GpPosterior gp_;
  GpMomentMatcher matcher_;
};

}  // namespace safepilco::core

#endif  // SAFEPILCO_CORE_RBF_POLICY_BLOCK_H_
