// Growing a joint Gaussian block by block, as MATLAB propagate.m does: a block y = f(z[idx])
// with moments (My, Sy) and C = S(idx, idx)^-1 cov(z[idx], y) gets cross-covariances
// cov(z, y) = S(:, idx) C with everything before it. Internal to the propagation code.
#ifndef SAFEPILCO_CORE_SRC_JOINT_GAUSSIAN_H_
#define SAFEPILCO_CORE_SRC_JOINT_GAUSSIAN_H_

#include <Eigen/Dense>
#include <vector>

namespace safepilco::core {

using Index = Eigen::Index;

Eigen::VectorXd gather(const Eigen::VectorXd& v, const std::vector<Index>& idx);
Eigen::MatrixXd gather(const Eigen::MatrixXd& S, const std::vector<Index>& idx);
void scatter_add(const Eigen::VectorXd& dv, const std::vector<Index>& idx, Eigen::VectorXd& v);
void scatter_add(const Eigen::MatrixXd& dS, const std::vector<Index>& idx, Eigen::MatrixXd& S);

// Writes the block at [n, n + k) of the preallocated joint (M, S); n = entries already there.
void append_block(Index n, const std::vector<Index>& idx, const Eigen::VectorXd& My, const Eigen::MatrixXd& Sy,
                  const Eigen::MatrixXd& C, Eigen::VectorXd& M, Eigen::MatrixXd& S);

// Reverse of append_block: moves the adjoint of block [n, n + k) of (dM, dS) into (dMy, dSy, dC)
// and the cross-covariance part into dS's first n rows/columns. S is the joint after the append.
void append_block_backward(Index n, Index k, const std::vector<Index>& idx, const Eigen::MatrixXd& C,
                           const Eigen::MatrixXd& S, Eigen::VectorXd& dM, Eigen::MatrixXd& dS, Eigen::VectorXd* dMy,
                           Eigen::MatrixXd* dSy, Eigen::MatrixXd* dC);

}  // namespace safepilco::core

#endif  // SAFEPILCO_CORE_SRC_JOINT_GAUSSIAN_H_
