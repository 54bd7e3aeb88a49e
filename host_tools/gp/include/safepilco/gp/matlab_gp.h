// MATLAB PILCO parity functions (pilco-matlab a0b48b7): gpr.m, hypCurb.m, train.m and the
// factorisations of gp0.m / gp1.m. Hyperparameters use MATLAB's (D+2) x E layout, one column per
// output: log lengthscales (D rows), log signal std, log noise std. safepilco-refcheck calls these.
#ifndef SAFEPILCO_GP_MATLAB_GP_H_
#define SAFEPILCO_GP_MATLAB_GP_H_

#include <Eigen/Dense>

#include "safepilco/core/gp_posterior.h"

namespace safepilco::gp {

// Negative log marginal likelihood per output (1 x E) and its gradient with respect to the
// log hyperparameters ((D+2) x E), as gpr.m (zero mean, ARD SE kernel plus noise, no jitter).
struct MatlabNlml {
  Eigen::RowVectorXd nlml;
  Eigen::MatrixXd dnlml;
};
MatlabNlml matlab_gpr(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets, const Eigen::MatrixXd& hyp);

// hypCurb.m: gpr plus the curbing penalties
//   sum_d ((log l_d - log std_d) / log ls)^30 + ((log sf - log sn) / log snr)^30.
// train.m uses snr = 1000, ls = 100, std = std(inputs) (sample std, N-1).
struct CurbSettings {
  double snr = 1000.0;
  double ls = 100.0;
  Eigen::RowVectorXd std;  // 1 x D
};
CurbSettings train_curb_settings(const Eigen::MatrixXd& inputs);
MatlabNlml matlab_hyp_curb(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets, const Eigen::MatrixXd& hyp,
                           const CurbSettings& curb);

// train.m's initialisation: log std(inputs), log std(targets), log(std(targets)/10).
Eigen::MatrixXd matlab_train_init(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets);

// A train.m-like fit: minimises hypCurb per output from `hyp_init` with L-BFGS (LBFGSpp) limited
// to `max_evaluations` objective evaluations (train.m: minimize.m BFGS, iter = [-300 0]). The
// optimiser differs from minimize.m, so the end point agrees with MATLAB only loosely; `nlml` is the
// final penalised objective per output (train.m's second output).
struct MatlabTrainResult {
  Eigen::MatrixXd hyp;      // (D+2) x E
  Eigen::RowVectorXd nlml;  // 1 x E, penalised objective at `hyp`
  Eigen::RowVectorXi evaluations;
};
MatlabTrainResult matlab_train(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                               const Eigen::MatrixXd& hyp_init, int max_evaluations = 300);

// The gp0.m factorisation of a full GP (no jitter) is core's full_gp_posterior
// (safepilco/core/gp_factorisation.h), which the parity tools, the trainer's rebuilt models and
// the RBF controller share.

// gp1.m FITC factorisation with inducing inputs `induce` (M x D) shared by all outputs and a ridge
// on K_mm (MATLAB: 1e-6). Returns the posterior on the inducing inputs: beta (M x E) gives the
// FITC mean, iK = K_mm^-1 - (K_mm + K_mn Lambda^-1 K_nm)^-1 the FITC predictive variance, so gp0's
// moment matching on it equals gp1. Throws FactorisationError if a factorisation fails.
core::GpPosterior matlab_fitc_posterior(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                                        const Eigen::MatrixXd& hyp, const Eigen::MatrixXd& induce, double ridge = 1e-6);

}  // namespace safepilco::gp

#endif  // SAFEPILCO_GP_MATLAB_GP_H_
