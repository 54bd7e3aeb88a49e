#include "joint_gaussian.h"

namespace safepilco::core {

Eigen::VectorXd gather(const Eigen::VectorXd& v, const std::vector<Index>& idx) {
  Eigen::VectorXd out(static_cast<Index>(idx.size()));
  for (size_t i = 0; i < idx.size(); ++i) out(static_cast<Index>(i)) = v(idx[i]);
  return out;
}

Eigen::MatrixXd gather(const Eigen::MatrixXd& S, const std::vector<Index>& idx) {
  const Index k = static_cast<Index>(idx.size());
  Eigen::MatrixXd out(k, k);
  for (Index j = 0; j < k; ++j) {
    for (Index i = 0; i < k; ++i) out(i, j) = S(idx[static_cast<size_t>(i)], idx[static_cast<size_t>(j)]);
  }
  return out;
}

void scatter_add(const Eigen::VectorXd& dv, const std::vector<Index>& idx, Eigen::VectorXd& v) {
  for (size_t i = 0; i < idx.size(); ++i) v(idx[i]) += dv(static_cast<Index>(i));
}

void scatter_add(const Eigen::MatrixXd& dS, const std::vector<Index>& idx, Eigen::MatrixXd& S) {
  const Index k = static_cast<Index>(idx.size());
  for (Index j = 0; j < k; ++j) {
    for (Index i = 0; i < k; ++i) S(idx[static_cast<size_t>(i)], idx[static_cast<size_t>(j)]) += dS(i, j);
  }
}

void append_block(Index n, const std::vector<Index>& idx, const Eigen::VectorXd& My, const Eigen::MatrixXd& Sy,
                  const Eigen::MatrixXd& C, Eigen::VectorXd& M, Eigen::MatrixXd& S) {
  const Index k = My.size();
  M.segment(n, k) = My;
  S.block(n, n, k, k) = Sy;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n, k);
  for (size_t i = 0; i < idx.size(); ++i) Q.noalias() += S.col(idx[i]).head(n) * C.row(static_cast<Index>(i));
  S.block(0, n, n, k) = Q;
  S.block(n, 0, k, n) = Q.transpose();
}

void append_block_backward(Index n, Index k, const std::vector<Index>& idx, const Eigen::MatrixXd& C,
                           const Eigen::MatrixXd& S, Eigen::VectorXd& dM, Eigen::MatrixXd& dS, Eigen::VectorXd* dMy,
                           Eigen::MatrixXd* dSy, Eigen::MatrixXd* dC) {
  *dMy = dM.segment(n, k);
  *dSy = dS.block(n, n, k, k);
  const Eigen::MatrixXd dQ = dS.block(0, n, n, k) + dS.block(n, 0, k, n).transpose();
  dC->resize(static_cast<Index>(idx.size()), k);
  for (size_t i = 0; i < idx.size(); ++i) {
    dC->row(static_cast<Index>(i)) = S.col(idx[i]).head(n).transpose() * dQ;
    dS.col(idx[i]).head(n) += dQ * C.row(static_cast<Index>(i)).transpose();
  }
}

}  // namespace safepilco::core
