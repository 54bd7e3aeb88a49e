// Genz's separation-of-variables estimate of a Gaussian box probability in 3+ dimensions, with
// its exact derivative (forward mode) with respect to the centred bounds and the covariance.
#ifndef SAFEPILCO_LEARN_SRC_MVN_QMC_H_
#define SAFEPILCO_LEARN_SRC_MVN_QMC_H_

#include <Eigen/Dense>
#include <vector>

#include "safepilco/learn/safe_probability.h"

namespace safepilco::learn::detail {

struct MvnBox {
  double value = 0.0;
  double error = 0.0;
  Eigen::VectorXd d_mean;  // k
  Eigen::MatrixXd d_cov;   // k x k, symmetric convention
};

// P(lo <= x <= hi) for x ~ N(mean, cov) in k = mean.size() dimensions.
MvnBox mvn_box_qmc(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, const Eigen::VectorXd& mean,
                   const Eigen::MatrixXd& cov, bool with_gradient, const QmcOptions& options);

}  // namespace safepilco::learn::detail

#endif  // SAFEPILCO_LEARN_SRC_MVN_QMC_H_
