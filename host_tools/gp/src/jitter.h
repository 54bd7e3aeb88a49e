// GP fitting's jitter policy on top of core's shifted Cholesky factorisation: bounded, reported
// jitter escalation. Factors live in the lower triangle of caller-owned matrices, so workspaces
// are reused across objective evaluations without allocation.
#ifndef SAFEPILCO_GP_SRC_JITTER_H_
#define SAFEPILCO_GP_SRC_JITTER_H_

#include <Eigen/Dense>

#include "safepilco/gp/fit.h"

namespace safepilco::gp::detail {

struct CholeskyOutcome {
  bool ok = false;
  double jitter = 0;  // added to the diagonal beyond `shift`
  int failures = 0;   // failed attempts (all of them when !ok)
};

// L (lower triangle of `factor`) with L L' = K + (shift + jitter) I, by core::shifted_cholesky.
// Without a policy only jitter = 0 is tried (MATLAB parity). With one, jitter = initial *
// mean(diag) * factor^k, k = 0..max_attempts-1, follows a failure. A non-finite K fails at once.
CholeskyOutcome jittered_cholesky(const Eigen::MatrixXd& K, double shift, const JitterPolicy* policy,
                                  Eigen::MatrixXd& factor);

}  // namespace safepilco::gp::detail

#endif  // SAFEPILCO_GP_SRC_JITTER_H_
