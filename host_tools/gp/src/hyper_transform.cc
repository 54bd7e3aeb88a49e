#include "hyper_transform.h"

#include <cmath>

namespace safepilco::gp::detail {
namespace {

double sigmoid(double u) { return 1.0 / (1.0 + std::exp(-u)); }

// -log Gamma(x; shape, rate) and its derivative in x.
double negative_log_gamma(const GammaPrior& p, double x, double* d_dx) {
  *d_dx = -((p.shape - 1.0) / x - p.rate);
  return -(p.shape * std::log(p.rate) - std::lgamma(p.shape) + (p.shape - 1.0) * std::log(x) - p.rate * x);
}

}  // namespace

double softplus(double u) { return u > 30.0 ? u + std::log1p(std::exp(-u)) : std::log1p(std::exp(u)); }

double softplus_inverse(double theta) {
  return theta > 30.0 ? theta + std::log(-std::expm1(-theta)) : std::log(std::expm1(theta));
}

HyperTransform::HyperTransform(Eigen::Index input_dim, double fixed_noise_variance, double noise_floor,
                               const HyperPriors& priors)
    : input_dim_(input_dim),
      train_noise_(fixed_noise_variance < 0),
      fixed_noise_variance_(fixed_noise_variance),
      noise_floor_(noise_floor),
      priors_(priors) {}

Eigen::VectorXd HyperTransform::to_log_hyp(const Eigen::VectorXd& u) const {
  const Eigen::Index D = input_dim_;
  Eigen::VectorXd h(D + 2);
  for (Eigen::Index d = 0; d < D; ++d) h(d) = std::log(softplus(u(d)));
  h(D) = 0.5 * std::log(softplus(u(D)));
  const double sn2 = train_noise_ ? softplus(u(D + 1)) + noise_floor_ : fixed_noise_variance_;
  h(D + 1) = 0.5 * std::log(sn2);
  return h;
}

Eigen::VectorXd HyperTransform::from_log_hyp(const Eigen::VectorXd& h) const {
  const Eigen::Index D = input_dim_;
  Eigen::VectorXd u(size());
  for (Eigen::Index d = 0; d < D; ++d) u(d) = softplus_inverse(std::exp(h(d)));
  u(D) = softplus_inverse(std::exp(2.0 * h(D)));
  if (train_noise_) {
    const double excess = std::exp(2.0 * h(D + 1)) - noise_floor_;
    u(D + 1) = softplus_inverse(std::max(excess, 1e-3 * std::max(noise_floor_, 1e-12)));
  }
  return u;
}

double HyperTransform::negative_log_prior(const Eigen::VectorXd& u, Eigen::Ref<Eigen::VectorXd> grad_u) const {
  if (!priors_.enabled) return 0.0;
  const Eigen::Index D = input_dim_;
  double value = 0.0;
  double d_dx = 0.0;
  for (Eigen::Index d = 0; d < D; ++d) {
    value += negative_log_gamma(priors_.lengthscale, softplus(u(d)), &d_dx);
    grad_u(d) += d_dx * sigmoid(u(d));
  }
  value += negative_log_gamma(priors_.signal_variance, softplus(u(D)), &d_dx);
  grad_u(D) += d_dx * sigmoid(u(D));
  if (train_noise_) {
    value += negative_log_gamma(priors_.noise_variance, softplus(u(D + 1)) + noise_floor_, &d_dx);
    grad_u(D + 1) += d_dx * sigmoid(u(D + 1));
  }
  return value;
}

void HyperTransform::pull_back(const Eigen::VectorXd& u, const Eigen::VectorXd& dnlml_dh,
                               Eigen::Ref<Eigen::VectorXd> grad_u) const {
  const Eigen::Index D = input_dim_;
  // h = log theta (lengthscales) or 1/2 log theta (variances); d theta / d u = sigmoid(u).
  for (Eigen::Index d = 0; d < D; ++d) grad_u(d) += dnlml_dh(d) * sigmoid(u(d)) / softplus(u(d));
  grad_u(D) += dnlml_dh(D) * 0.5 * sigmoid(u(D)) / softplus(u(D));
  if (train_noise_) {
    grad_u(D + 1) += dnlml_dh(D + 1) * 0.5 * sigmoid(u(D + 1)) / (softplus(u(D + 1)) + noise_floor_);
  }
}

}  // namespace safepilco::gp::detail
