#include "jitter.h"

#include <algorithm>
#include <cmath>

#include "safepilco/core/gp_factorisation.h"

namespace safepilco::gp::detail {

CholeskyOutcome jittered_cholesky(const Eigen::MatrixXd& K, double shift, const JitterPolicy* policy,
                                  Eigen::MatrixXd& factor) {
  CholeskyOutcome out;
  if (!K.allFinite() || !std::isfinite(shift)) {
    out.failures = 1;
    return out;
  }
  if (core::shifted_cholesky(K, shift, factor)) {
    out.ok = true;
    return out;
  }
  out.failures = 1;
  if (!policy) return out;
  double jitter = policy->initial * std::max(K.diagonal().mean() + shift, 1e-300);
  for (int attempt = 0; attempt < policy->max_attempts; ++attempt, jitter *= policy->factor) {
    if (core::shifted_cholesky(K, shift + jitter, factor)) {
      out.ok = true;
      out.jitter = jitter;
      return out;
    }
    ++out.failures;
  }
  return out;
}

}  // namespace safepilco::gp::detail
