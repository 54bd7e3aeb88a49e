// MATLAB conCat(con, gSin): u = max_u .* sin(v), v from the inner controller;
// C = s^-1 cov(x, u) = C_v * C_sin (gSin's C is non-zero only on the v block).
#include "safepilco/core/squashed_policy_block.h"

#include <numeric>
#include <stdexcept>

#include "safepilco/core/trig_moments.h"

namespace safepilco::core {

namespace {

struct SquashedTape final : PolicyTape {
  std::unique_ptr<PolicyTape> inner;
  ControlMoments unsquashed;
  Eigen::MatrixXd C_sin;  // U x U
};

std::vector<TrigTerm> squash_terms(const Eigen::VectorXd& max_u) {
  std::vector<Eigen::Index> idx(static_cast<size_t>(max_u.size()));
  std::iota(idx.begin(), idx.end(), Eigen::Index{0});
  return gsin_terms(idx, max_u);
}

}  // namespace

SquashedPolicyBlock::SquashedPolicyBlock(std::unique_ptr<PolicyBlock> inner, Eigen::VectorXd max_u)
    : inner_(std::move(inner)), max_u_(std::move(max_u)) {
  if (!inner_ || max_u_.size() != inner_->control_dim()) {
    throw std::invalid_argument("SquashedPolicyBlock: one max_u per control of the inner controller");
  }
}

Eigen::VectorXd SquashedPolicyBlock::action(const Eigen::VectorXd& x) const {
  return max_u_.cwiseProduct(inner_->action(x).array().sin().matrix());
}

std::unique_ptr<PolicyTape> SquashedPolicyBlock::make_tape() const {
  auto t = std::make_unique<SquashedTape>();
  t->inner = inner_->make_tape();
  return t;
}

ControlMoments SquashedPolicyBlock::moments(const Eigen::VectorXd& m, const Eigen::MatrixXd& s,
                                            PolicyTape* tape) const {
  auto* t = static_cast<SquashedTape*>(tape);
  ControlMoments v = inner_->moments(m, s, t ? t->inner.get() : nullptr);
  TrigMoments sq = trig_moments(v.M, v.S, squash_terms(max_u_));
  ControlMoments out{std::move(sq.M), std::move(sq.S), v.C * sq.C};
  if (t) {
    t->unsquashed = std::move(v);
    t->C_sin = std::move(sq.C);
  }
  return out;
}

void SquashedPolicyBlock::backward(const PolicyTape& tape, const ControlMoments& adj, Eigen::Ref<Eigen::VectorXd> dm,
                                   Eigen::Ref<Eigen::MatrixXd> ds, Eigen::Ref<Eigen::VectorXd> dparams) const {
  const auto& t = static_cast<const SquashedTape&>(tape);
  const Eigen::Index U = control_dim();
  ControlMoments dv;
  dv.M = Eigen::VectorXd::Zero(U);
  dv.S = Eigen::MatrixXd::Zero(U, U);
  Eigen::MatrixXd dC_sin;
  if (adj.C.size() != 0) {
    dv.C = adj.C * t.C_sin.transpose();
    dC_sin = t.unsquashed.C.transpose() * adj.C;
  }
  trig_moments_backward(t.unsquashed.M, t.unsquashed.S, squash_terms(max_u_), adj.M, adj.S, dC_sin, dv.M, dv.S);
  inner_->backward(*t.inner, dv, dm, ds, dparams);
}

std::unique_ptr<PolicyBlock> SquashedPolicyBlock::clone() const {
  return std::make_unique<SquashedPolicyBlock>(inner_->clone(), max_u_);
}

}  // namespace safepilco::core
