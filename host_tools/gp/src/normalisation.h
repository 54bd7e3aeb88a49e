// Column standardisation of inputs/targets and the exact fold of a fitted posterior back to raw
// coordinates.
#ifndef SAFEPILCO_GP_SRC_NORMALISATION_H_
#define SAFEPILCO_GP_SRC_NORMALISATION_H_

#include <Eigen/Dense>

#include "safepilco/core/gp_posterior.h"

namespace safepilco::gp::detail {

// x_fit = (x_raw - mean) / scale per column; the identity when disabled.
struct Standardiser {
  Eigen::RowVectorXd mean;
  Eigen::RowVectorXd scale;

  Eigen::MatrixXd to_fit(const Eigen::MatrixXd& raw) const;
  Eigen::MatrixXd to_raw(const Eigen::MatrixXd& fit) const;
};

// Column mean and sample standard deviation (N-1); a zero or undefined std is replaced by 1.
Eigen::RowVectorXd column_std(const Eigen::MatrixXd& A);
Standardiser make_standardiser(const Eigen::MatrixXd& A, bool enabled);

// Rewrites a posterior built in fitting coordinates as the same function of raw inputs with raw
// targets: inputs x -> raw, log l += log s_x, log sf and log sn += log s_y, beta /= s_y,
// iK /= s_y^2, target_offset = mean_y.
void fold_to_raw(const Standardiser& in, const Standardiser& out, core::GpPosterior* posterior);

// Raw MATLAB log hyperparameters of output a -> fitting coordinates (the inverse of the fold).
Eigen::VectorXd log_hyp_to_fit(const Standardiser& in, const Standardiser& out, Eigen::Index a,
                               const Eigen::VectorXd& raw_log_hyp);

}  // namespace safepilco::gp::detail

#endif  // SAFEPILCO_GP_SRC_NORMALISATION_H_
