// In-place Cholesky factorisation with bounded, reported jitter escalation, and the inverse from
// the factor. Factors live in the lower triangle of caller-owned matrices, so workspaces are
// reused across objective evaluations without allocation.
#ifndef SAFEPILCO_GP_SRC_CHOLESKY_H_
#define SAFEPILCO_GP_SRC_CHOLESKY_H_

#include <Eigen/Dense>

#include "safepilco/gp/fit.h"

namespace safepilco::gp::detail {

struct CholeskyOutcome {
  bool ok = false;
  double jitter = 0;  // added to the diagonal beyond `shift`
  int failures = 0;   // failed attempts (all of them when !ok)
};

// L (lower triangle of `factor`) with L L' = K + (shift + jitter) I. Without a policy only
// jitter = 0 is tried (MATLAB parity). With one, jitter = initial * mean(diag) * factor^k,
// k = 0..max_attempts-1, follows a failure. A non-finite K fails at once; a pivot counts only if
// positive and finite.
CholeskyOutcome shifted_cholesky(const Eigen::MatrixXd& K, double shift, const JitterPolicy* policy,
                                 Eigen::MatrixXd& factor);

// log det (L L') = 2 sum log diag L.
double log_det_from_factor(const Eigen::MatrixXd& factor);

// (L L')^-1 (symmetric, written into inv) by a recursive triangular inverse and a recursive
// L^-T L^-1 product (LAPACK's potri scheme: n^3 flops in all, not the 2 n^3 of two triangular
// solves against the identity). `factor` is overwritten with L^-1.
void inverse_from_factor(Eigen::MatrixXd& factor, Eigen::MatrixXd& inv);

}  // namespace safepilco::gp::detail

#endif  // SAFEPILCO_GP_SRC_CHOLESKY_H_
