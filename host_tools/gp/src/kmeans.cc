#include "kmeans.h"

#include <algorithm>
#include <numeric>
#include <vector>

namespace safepilco::gp::detail {
namespace {

// Squared distances between rows of X (n x D) and rows of C (M x D): n x M.
Eigen::MatrixXd squared_distances(const Eigen::MatrixXd& X, const Eigen::MatrixXd& C) {
  Eigen::MatrixXd d2(X.rows(), C.rows());
  d2.noalias() = -2.0 * X * C.transpose();
  d2.colwise() += X.rowwise().squaredNorm();
  d2.rowwise() += C.rowwise().squaredNorm().transpose();
  return d2.cwiseMax(0.0);
}

Eigen::Index draw_index(envs::Rng& rng, Eigen::Index n) {
  return std::min<Eigen::Index>(static_cast<Eigen::Index>(rng.uniform() * static_cast<double>(n)), n - 1);
}

}  // namespace

Eigen::MatrixXd kmeans_centres(const Eigen::MatrixXd& X, Eigen::Index M, int iterations, envs::Rng& rng) {
  const Eigen::Index n = X.rows();
  Eigen::MatrixXd C(M, X.cols());
  // k-means++: each next centre is drawn with probability proportional to D^2.
  C.row(0) = X.row(draw_index(rng, n));
  Eigen::VectorXd nearest = (X.rowwise() - C.row(0)).rowwise().squaredNorm();
  for (Eigen::Index k = 1; k < M; ++k) {
    const double total = nearest.sum();
    Eigen::Index pick = n - 1;
    if (total > 0) {
      const double target = rng.uniform() * total;
      double acc = 0;
      for (Eigen::Index i = 0; i < n; ++i) {
        acc += nearest(i);
        if (acc > target) {
          pick = i;
          break;
        }
      }
    } else {
      pick = draw_index(rng, n);  // fewer distinct points than centres
    }
    C.row(k) = X.row(pick);
    nearest = nearest.cwiseMin((X.rowwise() - C.row(k)).rowwise().squaredNorm());
  }
  // Lloyd iterations.
  std::vector<Eigen::Index> assignment(static_cast<std::size_t>(n), -1);
  for (int it = 0; it < iterations; ++it) {
    const Eigen::MatrixXd d2 = squared_distances(X, C);
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::Index best = 0;
      d2.row(i).minCoeff(&best);
      if (assignment[static_cast<std::size_t>(i)] != best) changed = true;
      assignment[static_cast<std::size_t>(i)] = best;
    }
    if (!changed) break;
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(M, X.cols());
    Eigen::VectorXd count = Eigen::VectorXd::Zero(M);
    for (Eigen::Index i = 0; i < n; ++i) {
      sum.row(assignment[static_cast<std::size_t>(i)]) += X.row(i);
      count(assignment[static_cast<std::size_t>(i)]) += 1.0;
    }
    for (Eigen::Index k = 0; k < M; ++k) {
      if (count(k) > 0) C.row(k) = sum.row(k) / count(k);
    }
  }
  return C;
}

Eigen::MatrixXd random_rows(const Eigen::MatrixXd& X, Eigen::Index M, envs::Rng& rng) {
  std::vector<Eigen::Index> index(static_cast<std::size_t>(X.rows()));
  std::iota(index.begin(), index.end(), Eigen::Index{0});
  Eigen::MatrixXd out(M, X.cols());
  for (Eigen::Index k = 0; k < M; ++k) {
    const Eigen::Index j = k + draw_index(rng, X.rows() - k);
    std::swap(index[static_cast<std::size_t>(k)], index[static_cast<std::size_t>(j)]);
    out.row(k) = X.row(index[static_cast<std::size_t>(k)]);
  }
  return out;
}

}  // namespace safepilco::gp::detail
