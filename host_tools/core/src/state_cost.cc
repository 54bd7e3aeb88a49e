// MATLAB lossSat.m / reward.m and the reference's ExponentialReward, LinearReward,
// CombinedRewards (algorithm.md 3.9).
#include "safepilco/core/state_cost.h"

#include <cmath>
#include <stdexcept>

namespace safepilco::core {

namespace {

constexpr double kVarianceClamp = 1e-12;

// E[exp(-1/2 (x - z)' W (x - z))] for x ~ N(m, s), with iSpW = W (I + s W)^-1 (symmetric) and
// u = iSpW (m - z): d value/dm = -value u, d value/ds = value (u u' - iSpW) / 2.
struct ExpMoment {
  double value;
  Eigen::VectorXd u;
  Eigen::MatrixXd iSpW;
};

ExpMoment exp_moment(const Eigen::MatrixXd& W, const Eigen::VectorXd& m, const Eigen::MatrixXd& s,
                     const Eigen::VectorXd& z) {
  const Eigen::Index D = W.rows();
  if (m.size() != D || s.rows() != D || s.cols() != D) {
    throw std::invalid_argument("exponential reward: state mean/covariance size != W size");
  }
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Eigen::MatrixXd::Identity(D, D) + s * W);
  const double det = lu.determinant();
  if (!(det > 0.0)) throw std::runtime_error("exponential reward: det(I + s W) <= 0");
  ExpMoment e;
  e.iSpW = W * lu.inverse();
  const Eigen::VectorXd delta = m - z;
  e.u = e.iSpW * delta;
  e.value = std::exp(-0.5 * delta.dot(e.u)) / std::sqrt(det);
  return e;
}

void exp_moment_backward(const ExpMoment& e, double dvalue, Eigen::Ref<Eigen::VectorXd> dm,
                         Eigen::Ref<Eigen::MatrixXd> ds) {
  dm -= dvalue * e.value * e.u;
  ds += (0.5 * dvalue * e.value) * (e.u * e.u.transpose() - e.iSpW);
}

}  // namespace

ExponentialReward::ExponentialReward(Eigen::MatrixXd W, Eigen::VectorXd target, bool clamp_variance)
    : W_(std::move(W)), target_(std::move(target)), clamp_variance_(clamp_variance) {
  if (W_.rows() != W_.cols() || target_.size() != W_.rows()) {
    throw std::invalid_argument("ExponentialReward: W must be D x D and the target D");
  }
}

CostMoments ExponentialReward::moments(const Eigen::VectorXd& m, const Eigen::MatrixXd& s) const {
  const ExpMoment e1 = exp_moment(W_, m, s, target_);
  const ExpMoment e2 = exp_moment(2.0 * W_, m, s, target_);
  CostMoments out;
  out.mean = e1.value;
  out.variance = e2.value - e1.value * e1.value;
  if (clamp_variance_ && out.variance < kVarianceClamp) out.variance = 0.0;
  out.C = -e1.value * e1.u;
  return out;
}

void ExponentialReward::backward(const Eigen::VectorXd& m, const Eigen::MatrixXd& s, double dmean, double dvar,
                                 const Eigen::VectorXd& dC, Eigen::Ref<Eigen::VectorXd> dm,
                                 Eigen::Ref<Eigen::MatrixXd> ds) const {
  const ExpMoment e1 = exp_moment(W_, m, s, target_);
  double d1 = dmean;
  if (dvar != 0.0) {
    const ExpMoment e2 = exp_moment(2.0 * W_, m, s, target_);
    const double var = e2.value - e1.value * e1.value;
    if (!(clamp_variance_ && var < kVarianceClamp)) {
      d1 -= 2.0 * dvar * e1.value;
      exp_moment_backward(e2, dvar, dm, ds);
    }
  }
  if (dC.size() != 0) {
    // C = -value u, u = iSpW (m - z), d iSpW = -iSpW ds iSpW.
    d1 -= dC.dot(e1.u);
    const Eigen::VectorXd du = -e1.value * dC;
    const Eigen::VectorXd iu = e1.iSpW * du;
    dm += iu;
    const Eigen::MatrixXd g = -iu * (m - target_).transpose() * e1.iSpW;
    ds += 0.5 * (g + g.transpose());
  }
  exp_moment_backward(e1, d1, dm, ds);
}

std::unique_ptr<StateCost> ExponentialReward::clone() const { return std::make_unique<ExponentialReward>(*this); }

SaturatingCost::SaturatingCost(Eigen::MatrixXd W, Eigen::VectorXd target)
    : reward_(std::move(W), std::move(target), true) {}

CostMoments SaturatingCost::moments(const Eigen::VectorXd& m, const Eigen::MatrixXd& s) const {
  CostMoments r = reward_.moments(m, s);
  r.mean = 1.0 - r.mean;
  r.C = -r.C;
  return r;
}

void SaturatingCost::backward(const Eigen::VectorXd& m, const Eigen::MatrixXd& s, double dmean, double dvar,
                              const Eigen::VectorXd& dC, Eigen::Ref<Eigen::VectorXd> dm,
                              Eigen::Ref<Eigen::MatrixXd> ds) const {
  const Eigen::VectorXd neg_dC = -dC;
  reward_.backward(m, s, -dmean, dvar, neg_dC, dm, ds);
}

std::unique_ptr<StateCost> SaturatingCost::clone() const { return std::make_unique<SaturatingCost>(*this); }

LinearReward::LinearReward(Eigen::VectorXd w) : w_(std::move(w)) {}

CostMoments LinearReward::moments(const Eigen::VectorXd& m, const Eigen::MatrixXd& s) const {
  if (m.size() != w_.size() || s.rows() != w_.size()) {
    throw std::invalid_argument("LinearReward: state size != weight size");
  }
  return CostMoments{w_.dot(m), w_.dot(s * w_), w_};
}

void LinearReward::backward(const Eigen::VectorXd&, const Eigen::MatrixXd&, double dmean, double dvar,
                            const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> dm,
                            Eigen::Ref<Eigen::MatrixXd> ds) const {
  dm += dmean * w_;
  ds += dvar * w_ * w_.transpose();
}

std::unique_ptr<StateCost> LinearReward::clone() const { return std::make_unique<LinearReward>(*this); }

CombinedReward::CombinedReward(std::vector<std::unique_ptr<StateCost>> parts, std::vector<double> coefficients)
    : parts_(std::move(parts)), coefficients_(std::move(coefficients)) {
  if (parts_.empty() || parts_.size() != coefficients_.size()) {
    throw std::invalid_argument("CombinedReward: one coefficient per part, at least one part");
  }
  for (const auto& p : parts_) {
    if (!p || p->state_dim() != parts_[0]->state_dim()) {
      throw std::invalid_argument("CombinedReward: parts must share the state dimension");
    }
  }
}

CombinedReward::CombinedReward(const CombinedReward& other) : StateCost(other), coefficients_(other.coefficients_) {
  for (const auto& p : other.parts_) parts_.push_back(p->clone());
}

Eigen::Index CombinedReward::state_dim() const { return parts_[0]->state_dim(); }

CostMoments CombinedReward::moments(const Eigen::VectorXd& m, const Eigen::MatrixXd& s) const {
  CostMoments out;
  out.C = Eigen::VectorXd::Zero(m.size());
  for (size_t k = 0; k < parts_.size(); ++k) {
    const CostMoments p = parts_[k]->moments(m, s);
    const double c = coefficients_[k];
    out.mean += c * p.mean;
    out.variance += c * c * p.variance;
    out.C += c * p.C;
  }
  return out;
}

void CombinedReward::backward(const Eigen::VectorXd& m, const Eigen::MatrixXd& s, double dmean, double dvar,
                              const Eigen::VectorXd& dC, Eigen::Ref<Eigen::VectorXd> dm,
                              Eigen::Ref<Eigen::MatrixXd> ds) const {
  for (size_t k = 0; k < parts_.size(); ++k) {
    const double c = coefficients_[k];
    const Eigen::VectorXd dCk = dC.size() != 0 ? Eigen::VectorXd(c * dC) : Eigen::VectorXd();
    parts_[k]->backward(m, s, c * dmean, c * c * dvar, dCk, dm, ds);
  }
}

std::unique_ptr<StateCost> CombinedReward::clone() const { return std::make_unique<CombinedReward>(*this); }

}  // namespace safepilco::core
