#include "kernel.h"

namespace safepilco::gp::detail {

Eigen::MatrixXd scale_inputs(const Eigen::MatrixXd& X, const Eigen::VectorXd& log_lengthscales) {
  const Eigen::VectorXd inv_l = (-log_lengthscales.array()).exp();
  return X * inv_l.asDiagonal();
}

Eigen::MatrixXd se_kernel(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double sf2) {
  const Eigen::VectorXd a2 = A.rowwise().squaredNorm();
  const Eigen::VectorXd b2 = B.rowwise().squaredNorm();
  Eigen::MatrixXd K(A.rows(), B.rows());
  K.noalias() = -2.0 * A * B.transpose();
  K.colwise() += a2;
  K.rowwise() += b2.transpose();
  return sf2 * (-0.5 * K.array().max(0.0)).exp().matrix();
}

}  // namespace safepilco::gp::detail
