#include "cholesky.h"

#include <cmath>

namespace safepilco::gp::detail {
namespace {

bool factorised(const Eigen::LLT<Eigen::MatrixXd>& llt) {
  if (llt.info() != Eigen::Success) return false;
  // Eigen accepts NaN pivots; require a positive finite diagonal.
  const auto d = llt.matrixLLT().diagonal().array();
  return d.isFinite().all() && (d > 0.0).all();
}

}  // namespace

JitteredCholesky cholesky_exact(const Eigen::MatrixXd& A) {
  JitteredCholesky out;
  if (!A.allFinite()) {
    out.failures = 1;
    return out;
  }
  out.llt.compute(A);
  out.ok = factorised(out.llt);
  out.failures = out.ok ? 0 : 1;
  return out;
}

JitteredCholesky cholesky_with_jitter(const Eigen::MatrixXd& A, const JitterPolicy& policy) {
  JitteredCholesky out = cholesky_exact(A);
  if (out.ok || !A.allFinite()) return out;
  const double scale = std::max(A.diagonal().mean(), 1e-300);
  double jitter = policy.initial * scale;
  Eigen::MatrixXd B = A;
  for (int attempt = 0; attempt < policy.max_attempts; ++attempt, jitter *= policy.factor) {
    B.diagonal() = A.diagonal().array() + jitter;
    out.llt.compute(B);
    if (factorised(out.llt)) {
      out.ok = true;
      out.jitter = jitter;
      return out;
    }
    ++out.failures;
  }
  return out;
}

double log_det(const Eigen::LLT<Eigen::MatrixXd>& llt) {
  return 2.0 * llt.matrixLLT().diagonal().array().log().sum();
}

}  // namespace safepilco::gp::detail
