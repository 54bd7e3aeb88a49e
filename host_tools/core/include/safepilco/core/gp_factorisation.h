// The full-GP factorisation MATLAB PILCO caches in gp0/gp2: K = k(X, X), iK = (K + sn^2 I)^-1
// through a Cholesky factor, beta = iK y. And its reverse pass, which the RBF controller (gp2d)
// needs to differentiate through beta.
#ifndef SAFEPILCO_CORE_GP_FACTORISATION_H_
#define SAFEPILCO_CORE_GP_FACTORISATION_H_

#include <Eigen/Dense>

#include "safepilco/core/gp_posterior.h"

namespace safepilco::core {

// SE-ARD kernel matrix of output a: sf^2 exp(-1/2 sum_d (x_id - x_jd)^2 / l_d^2). hyp column
// in MATLAB layout (D+2).
Eigen::MatrixXd se_kernel(const Eigen::MatrixXd& x, const Eigen::VectorXd& hyp_column);

// inputs n x D, targets n x E, hyp (D+2) x E. Throws std::runtime_error naming the output when
// K + sn^2 I is not positive definite (no silent jitter here: GP fitting owns that policy).
GpPosterior full_gp_posterior(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                              const Eigen::MatrixXd& hyp);

// Reverse pass of beta = (K(inputs, hyp) + sn^2 I)^-1 targets for the posterior gp built by
// full_gp_posterior. Adds to d_inputs (n x D), d_targets (n x E), d_hyp ((D+2) x E).
void full_gp_beta_backward(const GpPosterior& gp, const Eigen::MatrixXd& d_beta, Eigen::Ref<Eigen::MatrixXd> d_inputs,
                           Eigen::Ref<Eigen::MatrixXd> d_targets, Eigen::Ref<Eigen::MatrixXd> d_hyp);

}  // namespace safepilco::core

#endif  // SAFEPILCO_CORE_GP_FACTORISATION_H_
