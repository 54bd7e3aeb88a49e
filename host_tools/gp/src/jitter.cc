#include "jitter.h"

#include <algorithm>
#include <cmath>

#include "safepilco/core/gp_factorisation.h"

namespace safepilco::gp::detail {

CholeskyOutcome jittered_cholesky(const Eigen::MatrixXd& K, double shift, const JitterPolicy* policy,
                                  Eigen::MatrixXd& factor) {
  CholeskyOutcome out;
  if (core::shifted_cholesky(K, shift, factor)) {
    out.ok = true;
    return out;
  }
  out.failures = 1;
  // A K or shift that is not finite fails at every jitter (shifted_cholesky checks both; only
  // after a failure is it worth a second pass over K here).
  if (!policy || !std::isfinite(shift) || !K.allFinite()) return out;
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
