// FITC sparse GP for one output (MATLAB gp1.m's approximation): negative log marginal likelihood
// with gradients in the log hyperparameters h = [log l; log sf; log sn] and in the inducing inputs
// Z, and the factorisation moment matching uses. Covariance of y:
//   C = Q + diag(k_nn - diag Q) + sn^2 I,  Q = K_nm K_mm^-1 K_mn,  K_mm with a ridge.
#ifndef SAFEPILCO_GP_SRC_FITC_H_
#define SAFEPILCO_GP_SRC_FITC_H_

#include <Eigen/Dense>

#include "safepilco/gp/fit.h"

namespace safepilco::gp::detail {

// Buffers reused across evaluations of one output (several are M x n).
struct FitcWorkspace {
  Eigen::MatrixXd Xs, Zs, Kmm, Lmm, Kmn, V0, V, VVt, La, S, RX, TZ;
};

struct FitcEval {
  bool ok = false;
  double nlml = 0;
  Eigen::VectorXd dnlml_dh;  // D+2 (empty unless requested)
  Eigen::MatrixXd dnlml_dZ;  // M x D (empty unless requested)
  double jitter = 0;         // on K_mm, beyond the ridge
  int failures = 0;
};

// jitter == nullptr: exact (MATLAB). Gradients are computed when `gradient` is true; dnlml_dZ
// only when also `gradient_inducing`.
FitcEval fitc_nlml(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::MatrixXd& Z,
                   const Eigen::VectorXd& h, double ridge, const JitterPolicy* jitter, bool gradient,
                   bool gradient_inducing, FitcWorkspace& ws);

struct FitcFactor {
  bool ok = false;
  Eigen::VectorXd beta;  // (K_mm + K_mn L^-1 K_nm)^-1 K_mn L^-1 y, L = FITC diagonal + sn^2
  Eigen::MatrixXd iK;    // K_mm^-1 - (K_mm + K_mn L^-1 K_nm)^-1
  double jitter = 0;
  int failures = 0;
};
FitcFactor fitc_factorise(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::MatrixXd& Z,
                          const Eigen::VectorXd& h, double ridge, const JitterPolicy* jitter);

}  // namespace safepilco::gp::detail

#endif  // SAFEPILCO_GP_SRC_FITC_H_
