// Cholesky factorisation with bounded, reported jitter escalation.
#ifndef SAFEPILCO_GP_SRC_CHOLESKY_H_
#define SAFEPILCO_GP_SRC_CHOLESKY_H_

#include <Eigen/Dense>

#include "safepilco/gp/fit.h"

namespace safepilco::gp::detail {

struct JitteredCholesky {
  Eigen::LLT<Eigen::MatrixXd> llt;
  double jitter = 0;  // added to the diagonal of the factorised matrix
  int failures = 0;   // failed attempts before success (or in total when !ok)
  bool ok = false;
};

// Factorises A, then A + j I with j = policy.initial * mean(diag A) * factor^k, k = 0..max-1,
// until one succeeds. A non-finite A fails at once (ok = false). A pivot is accepted only if it
// is positive and finite.
JitteredCholesky cholesky_with_jitter(const Eigen::MatrixXd& A, const JitterPolicy& policy);

// No jitter at all (MATLAB parity): ok = false when A is not positive definite.
JitteredCholesky cholesky_exact(const Eigen::MatrixXd& A);

// log det A = 2 sum log diag L.
double log_det(const Eigen::LLT<Eigen::MatrixXd>& llt);

}  // namespace safepilco::gp::detail

#endif  // SAFEPILCO_GP_SRC_CHOLESKY_H_
