// Full-GP negative log marginal likelihood, its gradient, and the gp0.m factorisation, for one
// output with MATLAB log hyperparameters h = [log l (D); log sf; log sn].
#ifndef SAFEPILCO_GP_SRC_FULL_GP_H_
#define SAFEPILCO_GP_SRC_FULL_GP_H_

#include <Eigen/Dense>

#include "safepilco/gp/fit.h"

namespace safepilco::gp::detail {

// Buffers reused across evaluations of one output (n x n matrices: allocating them afresh costs
// more than the arithmetic for n ~ 1000).
struct FullGpWorkspace {
  Eigen::MatrixXd Xs, K, L, W, GX;
};

struct FullGpEval {
  bool ok = false;  // false: K + sn^2 I could not be factorised
  double nlml = 0;
  Eigen::VectorXd dnlml;  // D+2, with respect to h (jitter treated as a constant)
  double jitter = 0;
  int failures = 0;
};

// jitter == nullptr: no jitter (MATLAB gpr.m). gradient == false leaves dnlml empty.
FullGpEval full_gp_nlml(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& h,
                        const JitterPolicy* jitter, bool gradient, FullGpWorkspace& ws);

struct FullGpFactor {
  bool ok = false;
  Eigen::VectorXd beta;  // (K + (sn^2 + jitter) I)^-1 y
  Eigen::MatrixXd iK;    // (K + (sn^2 + jitter) I)^-1
  double jitter = 0;
  int failures = 0;
};
FullGpFactor full_gp_factorise(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& h,
                               const JitterPolicy* jitter);

}  // namespace safepilco::gp::detail

#endif  // SAFEPILCO_GP_SRC_FULL_GP_H_
