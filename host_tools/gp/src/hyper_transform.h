// The unconstrained parameterisation of one output's hyperparameters and its Gamma priors.
// u = [u_l (D); u_sf2; u_sn2 (only if the noise is trained)], with l = softplus(u_l),
// sf^2 = softplus(u_sf2), sn^2 = softplus(u_sn2) + floor (or the fixed noise).
#ifndef SAFEPILCO_GP_SRC_HYPER_TRANSFORM_H_
#define SAFEPILCO_GP_SRC_HYPER_TRANSFORM_H_

#include <Eigen/Dense>

#include "safepilco/gp/fit.h"

namespace safepilco::gp::detail {

double softplus(double u);
double softplus_inverse(double theta);  // theta > 0

class HyperTransform {
 public:
  // fixed_noise_variance < 0 means the noise is trained.
  HyperTransform(Eigen::Index input_dim, double fixed_noise_variance, double noise_floor, const HyperPriors& priors);

  Eigen::Index size() const { return input_dim_ + (train_noise_ ? 2 : 1); }
  bool trains_noise() const { return train_noise_; }

  // MATLAB log hyperparameters [log l; log sf; log sn] (D+2) of u.
  Eigen::VectorXd to_log_hyp(const Eigen::VectorXd& u) const;
  // Inverse of to_log_hyp (the noise is clamped just above the floor; a fixed noise is ignored).
  Eigen::VectorXd from_log_hyp(const Eigen::VectorXd& h) const;

  // -log prior(theta(u)) (0 when priors are disabled); adds its u-gradient to grad_u.
  double negative_log_prior(const Eigen::VectorXd& u, Eigen::Ref<Eigen::VectorXd> grad_u) const;
  // Chain rule: adds (d h / d u)' dnlml_dh to grad_u.
  void pull_back(const Eigen::VectorXd& u, const Eigen::VectorXd& dnlml_dh, Eigen::Ref<Eigen::VectorXd> grad_u) const;

 private:
  Eigen::Index input_dim_;
  bool train_noise_;
  double fixed_noise_variance_;
  double noise_floor_;
  HyperPriors priors_;
};

}  // namespace safepilco::gp::detail

#endif  // SAFEPILCO_GP_SRC_HYPER_TRANSFORM_H_
