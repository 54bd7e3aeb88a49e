// MATLAB conlin.m: M = W m + b, S = W s W' (symmetrised), C = W'.
#include "safepilco/core/linear_policy_block.h"

#include <stdexcept>
#include <string>

namespace safepilco::core {

namespace {
struct LinearTape final : PolicyTape {
  Eigen::VectorXd m;
  Eigen::MatrixXd s;
};
}  // namespace

LinearPolicyBlock::LinearPolicyBlock(Eigen::MatrixXd W, Eigen::VectorXd b) : W_(std::move(W)), b_(std::move(b)) {
  if (b_.size() != W_.rows()) throw std::invalid_argument("LinearPolicyBlock: b must have W.rows() entries");
}

Eigen::VectorXd LinearPolicyBlock::params() const {
  Eigen::VectorXd p(num_params());
  p << b_, W_.reshaped();
  return p;
}

void LinearPolicyBlock::set_params(const Eigen::VectorXd& p) {
  if (p.size() != num_params() || !p.allFinite()) {
    throw std::invalid_argument("LinearPolicyBlock::set_params: expected " + std::to_string(num_params()) +
                                " finite values");
  }
  b_ = p.head(b_.size());
  W_.reshaped() = p.tail(W_.size());
}

Eigen::VectorXd LinearPolicyBlock::action(const Eigen::VectorXd& x) const { return W_ * x + b_; }

std::unique_ptr<PolicyTape> LinearPolicyBlock::make_tape() const { return std::make_unique<LinearTape>(); }

ControlMoments LinearPolicyBlock::moments(const Eigen::VectorXd& m, const Eigen::MatrixXd& s, PolicyTape* tape) const {
  if (m.size() != input_dim()) throw std::invalid_argument("LinearPolicyBlock: input size mismatch");
  if (tape) {
    auto& t = static_cast<LinearTape&>(*tape);
    t.m = m;
    t.s = s;
  }
  ControlMoments out;
  out.M = W_ * m + b_;
  const Eigen::MatrixXd S = W_ * s * W_.transpose();
  out.S = 0.5 * (S + S.transpose());
  out.C = W_.transpose();
  return out;
}

void LinearPolicyBlock::backward(const PolicyTape& tape, const ControlMoments& adj, Eigen::Ref<Eigen::VectorXd> dm,
                                 Eigen::Ref<Eigen::MatrixXd> ds, Eigen::Ref<Eigen::VectorXd> dparams) const {
  const auto& t = static_cast<const LinearTape&>(tape);
  const Eigen::Index U = control_dim();
  Eigen::MatrixXd dW = Eigen::MatrixXd::Zero(W_.rows(), W_.cols());
  if (adj.M.size() != 0) {
    dm += W_.transpose() * adj.M;
    dparams.head(U) += adj.M;
    dW += adj.M * t.m.transpose();
  }
  if (adj.S.size() != 0) {
    const Eigen::MatrixXd dS = 0.5 * (adj.S + adj.S.transpose());
    ds += W_.transpose() * dS * W_;
    dW += dS * W_ * (t.s + t.s.transpose());
  }
  if (adj.C.size() != 0) dW += adj.C.transpose();
  dparams.tail(W_.size()) += dW.reshaped();
}

std::unique_ptr<PolicyBlock> LinearPolicyBlock::clone() const { return std::make_unique<LinearPolicyBlock>(*this); }

}  // namespace safepilco::core
