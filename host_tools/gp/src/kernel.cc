#include "kernel.h"

namespace safepilco::gp::detail {

void scale_inputs(const Eigen::MatrixXd& X, const Eigen::VectorXd& log_lengthscales, Eigen::MatrixXd& Xs) {
  Xs.resize(X.rows(), X.cols());
  Xs.noalias() = X * (-log_lengthscales.array()).exp().matrix().asDiagonal();
}

Eigen::MatrixXd scale_inputs(const Eigen::MatrixXd& X, const Eigen::VectorXd& log_lengthscales) {
  Eigen::MatrixXd Xs;
  scale_inputs(X, log_lengthscales, Xs);
  return Xs;
}

void se_kernel(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double sf2, Eigen::MatrixXd& K) {
  K.resize(A.rows(), B.rows());
  K.noalias() = -2.0 * A * B.transpose();
  K.colwise() += A.rowwise().squaredNorm();
  K.rowwise() += B.rowwise().squaredNorm().transpose();
  K.array() = sf2 * (-0.5 * K.array().max(0.0)).exp();
}

Eigen::MatrixXd se_kernel(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double sf2) {
  Eigen::MatrixXd K;
  se_kernel(A, B, sf2, K);
  return K;
}

}  // namespace safepilco::gp::detail
