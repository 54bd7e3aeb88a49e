#include "cholesky.h"

#include <cmath>

namespace safepilco::gp::detail {
namespace {

constexpr Eigen::Index kLeafSize = 64;

bool try_factorise(const Eigen::MatrixXd& K, double diagonal_add, Eigen::MatrixXd& factor) {
  factor = K;
  factor.diagonal().array() += diagonal_add;
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(factor);
  if (llt.info() != Eigen::Success) return false;
  // Eigen accepts NaN pivots; require a positive finite diagonal.
  const auto d = factor.diagonal().array();
  return d.isFinite().all() && (d > 0.0).all();
}

// Lower-triangular L -> L^-1 in place (upper part untouched). With L = [A 0; B C],
// L^-1 = [A^-1 0; -C^-1 B A^-1  C^-1]; the off-diagonal block is formed by in-place triangular
// solves with the original A and C before those are inverted.
void invert_lower(Eigen::Ref<Eigen::MatrixXd> L) {
  const Eigen::Index n = L.rows();
  if (n <= kLeafSize) {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kLeafSize, kLeafSize> inv =
        Eigen::MatrixXd::Identity(n, n);
    L.triangularView<Eigen::Lower>().solveInPlace(inv);
    L.triangularView<Eigen::Lower>() = inv;
    return;
  }
  const Eigen::Index k = n / 2;
  auto A = L.topLeftCorner(k, k);
  auto B = L.bottomLeftCorner(n - k, k);
  auto C = L.bottomRightCorner(n - k, n - k);
  C.triangularView<Eigen::Lower>().solveInPlace(B);
  A.triangularView<Eigen::Lower>().template solveInPlace<Eigen::OnTheRight>(B);
  B = -B;
  invert_lower(A);
  invert_lower(C);
}

// Lower triangle of L' L for lower-triangular L, into W. With L = [A 0; B C]:
// L'L = [A'A + B'B, B'C; C'B, C'C].
void lower_gram(const Eigen::Ref<const Eigen::MatrixXd>& L, Eigen::Ref<Eigen::MatrixXd> W) {
  const Eigen::Index n = L.rows();
  if (n <= kLeafSize) {
    W.triangularView<Eigen::Lower>() =
        L.triangularView<Eigen::Lower>().transpose() * L.triangularView<Eigen::Lower>().toDenseMatrix();
    return;
  }
  const Eigen::Index k = n / 2;
  const auto B = L.bottomLeftCorner(n - k, k);
  const auto C = L.bottomRightCorner(n - k, n - k);
  lower_gram(L.topLeftCorner(k, k), W.topLeftCorner(k, k));
  W.topLeftCorner(k, k).selfadjointView<Eigen::Lower>().rankUpdate(B.transpose());
  W.bottomLeftCorner(n - k, k).noalias() = C.triangularView<Eigen::Lower>().transpose() * B;
  lower_gram(C, W.bottomRightCorner(n - k, n - k));
}

}  // namespace

CholeskyOutcome shifted_cholesky(const Eigen::MatrixXd& K, double shift, const JitterPolicy* policy,
                                 Eigen::MatrixXd& factor) {
  CholeskyOutcome out;
  if (!K.allFinite() || !std::isfinite(shift)) {
    out.failures = 1;
    return out;
  }
  if (try_factorise(K, shift, factor)) {
    out.ok = true;
    return out;
  }
  out.failures = 1;
  if (!policy) return out;
  double jitter = policy->initial * std::max(K.diagonal().mean() + shift, 1e-300);
  for (int attempt = 0; attempt < policy->max_attempts; ++attempt, jitter *= policy->factor) {
    if (try_factorise(K, shift + jitter, factor)) {
      out.ok = true;
      out.jitter = jitter;
      return out;
    }
    ++out.failures;
  }
  return out;
}

double log_det_from_factor(const Eigen::MatrixXd& factor) { return 2.0 * factor.diagonal().array().log().sum(); }

void inverse_from_factor(Eigen::MatrixXd& factor, Eigen::MatrixXd& inv) {
  const Eigen::Index n = factor.rows();
  invert_lower(factor);
  factor.triangularView<Eigen::StrictlyUpper>().setZero();
  inv.resize(n, n);
  lower_gram(factor, inv);
  inv.triangularView<Eigen::StrictlyUpper>() = inv.transpose();
}

}  // namespace safepilco::gp::detail
