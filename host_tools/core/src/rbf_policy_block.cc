// MATLAB congp.m: gp2 on the policy's pseudo-training set with sf = 1, sn = 0.01 forced.
#include "safepilco/core/rbf_policy_block.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "safepilco/core/gp_factorisation.h"

namespace safepilco::core {

namespace {

const double kLogSignalStd = 0.0;            // sf = 1
const double kLogNoiseStd = std::log(0.01);  // sn = 0.01, K + 1e-4 I

struct RbfTape final : PolicyTape {
  GpMomentTape gp;
};

Eigen::MatrixXd policy_hyp(const Eigen::MatrixXd& log_lengthscales) {
  Eigen::MatrixXd hyp(log_lengthscales.rows() + 2, log_lengthscales.cols());
  hyp.topRows(log_lengthscales.rows()) = log_lengthscales;
  hyp.row(log_lengthscales.rows()).setConstant(kLogSignalStd);
  hyp.row(log_lengthscales.rows() + 1).setConstant(kLogNoiseStd);
  return hyp;
}

}  // namespace

RbfPolicyBlock::RbfPolicyBlock(Eigen::MatrixXd centres, Eigen::MatrixXd pseudo_targets,
                               Eigen::MatrixXd log_lengthscales)
    : targets_(std::move(pseudo_targets)),
      gp_(full_gp_posterior(centres, targets_, policy_hyp(log_lengthscales))),
      matcher_(gp_, GpMomentKind::kMeanOnly) {}

RbfPolicyBlock::RbfPolicyBlock(const RbfPolicyBlock& other)
    : PolicyBlock(other), targets_(other.targets_), gp_(other.gp_), matcher_(gp_, GpMomentKind::kMeanOnly) {}

RbfPolicyBlock& RbfPolicyBlock::operator=(const RbfPolicyBlock& other) {
  targets_ = other.targets_;
  gp_ = other.gp_;
  matcher_ = GpMomentMatcher(gp_, GpMomentKind::kMeanOnly);
  return *this;
}

void RbfPolicyBlock::refactorise() {
  gp_ = full_gp_posterior(gp_.inputs, targets_, gp_.hyp);  // matcher_ keeps pointing at gp_
}

Eigen::Index RbfPolicyBlock::num_params() const { return gp_.hyp.size() + gp_.inputs.size() + targets_.size(); }

Eigen::VectorXd RbfPolicyBlock::params() const {
  Eigen::VectorXd p(num_params());
  p << gp_.hyp.reshaped(), gp_.inputs.reshaped(), targets_.reshaped();
  return p;
}

void RbfPolicyBlock::set_params(const Eigen::VectorXd& p) {
  if (p.size() != num_params() || !p.allFinite()) {
    throw std::invalid_argument("RbfPolicyBlock::set_params: expected " + std::to_string(num_params()) +
                                " finite values");
  }
  const Eigen::Index nh = gp_.hyp.size(), ni = gp_.inputs.size();
  Eigen::MatrixXd hyp = p.head(nh).reshaped(gp_.hyp.rows(), gp_.hyp.cols());
  gp_.hyp = policy_hyp(hyp.topRows(input_dim()));
  gp_.inputs.reshaped() = p.segment(nh, ni);
  targets_.reshaped() = p.tail(targets_.size());
  refactorise();
}

Eigen::VectorXd RbfPolicyBlock::action(const Eigen::VectorXd& x) const {
  if (x.size() != input_dim()) throw std::invalid_argument("RbfPolicyBlock::action: state size mismatch");
  const Eigen::Index D = input_dim();
  Eigen::VectorXd u(control_dim());
  const Eigen::MatrixXd nu = gp_.inputs.rowwise() - x.transpose();
  for (Eigen::Index a = 0; a < u.size(); ++a) {
    const Eigen::VectorXd il2 = (-2.0 * gp_.hyp.col(a).head(D)).array().exp().matrix();
    const Eigen::VectorXd k = (-0.5 * (nu.cwiseAbs2() * il2)).array().exp().matrix();
    u(a) = k.dot(gp_.beta.col(a));
  }
  return u;
}

std::unique_ptr<PolicyTape> RbfPolicyBlock::make_tape() const { return std::make_unique<RbfTape>(); }

ControlMoments RbfPolicyBlock::moments(const Eigen::VectorXd& m, const Eigen::MatrixXd& s, PolicyTape* tape) const {
  GpMoments g = matcher_.forward(m, s, tape ? &static_cast<RbfTape*>(tape)->gp : nullptr);
  return ControlMoments{std::move(g.M), std::move(g.S), std::move(g.V)};
}

void RbfPolicyBlock::backward(const PolicyTape& tape, const ControlMoments& adj, Eigen::Ref<Eigen::VectorXd> dm,
                              Eigen::Ref<Eigen::MatrixXd> ds, Eigen::Ref<Eigen::VectorXd> dparams) const {
  GpModelAdjoint model;
  matcher_.backward(static_cast<const RbfTape&>(tape).gp, adj.M, adj.S, adj.C, dm, ds, &model);
  Eigen::MatrixXd d_targets = Eigen::MatrixXd::Zero(targets_.rows(), targets_.cols());
  full_gp_beta_backward(gp_, model.beta, model.inputs, d_targets, model.hyp);
  model.hyp.bottomRows(2).setZero();  // sf and sn are fixed
  const Eigen::Index nh = gp_.hyp.size(), ni = gp_.inputs.size();
  dparams.head(nh) += model.hyp.reshaped();
  dparams.segment(nh, ni) += model.inputs.reshaped();
  dparams.tail(targets_.size()) += d_targets.reshaped();
}

std::unique_ptr<PolicyBlock> RbfPolicyBlock::clone() const { return std::make_unique<RbfPolicyBlock>(*this); }

}  // namespace safepilco::core
