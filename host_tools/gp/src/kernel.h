// ARD squared-exponential kernel on inputs pre-scaled by the lengthscales.
#ifndef SAFEPILCO_GP_SRC_KERNEL_H_
#define SAFEPILCO_GP_SRC_KERNEL_H_

#include <Eigen/Dense>

namespace safepilco::gp::detail {

// X with column d divided by lengthscale exp(log_lengthscales(d)), written into Xs.
void scale_inputs(const Eigen::MatrixXd& X, const Eigen::VectorXd& log_lengthscales, Eigen::MatrixXd& Xs);
Eigen::MatrixXd scale_inputs(const Eigen::MatrixXd& X, const Eigen::VectorXd& log_lengthscales);

// K = sf2 * exp(-|a_i - b_j|^2 / 2) for rows a_i of A and b_j of B (both already scaled). The
// squared distance is expanded as |a|^2 + |b|^2 - 2 a.b (as MATLAB's maha.m) and clamped at 0.
// K is resized only if its shape differs, so a workspace matrix is reused without allocation.
void se_kernel(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double sf2, Eigen::MatrixXd& K);
Eigen::MatrixXd se_kernel(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double sf2);

}  // namespace safepilco::gp::detail

#endif  // SAFEPILCO_GP_SRC_KERNEL_H_
