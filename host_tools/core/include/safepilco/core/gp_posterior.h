// What moment matching needs from a fitted multi-output GP: the "factorisations" of MATLAB
// PILCO. One ARD squared-exponential GP per output, all sharing the same input points. A full GP
// stores its training inputs, a FITC sparse GP its inducing inputs; both use the same gp0 code.
#ifndef SAFEPILCO_CORE_GP_POSTERIOR_H_
#define SAFEPILCO_CORE_GP_POSTERIOR_H_

#include <Eigen/Dense>
#include <vector>

namespace safepilco::core {

struct GpPosterior {
  Eigen::MatrixXd inputs;           // n x D, in raw (un-normalised) input coordinates
  Eigen::MatrixXd hyp;              // (D+2) x E, MATLAB layout: log lengthscales, log sigma_f, log sigma_n
  Eigen::MatrixXd beta;             // n x E, (K + sigma_n^2 I)^-1 (y - offset) for a full GP
  std::vector<Eigen::MatrixXd> iK;  // E matrices n x n: predictive variance = sigma_f^2 - k' iK k
  Eigen::VectorXd target_offset;    // E, added to every predicted mean (target normalisation); zeros if unused

  Eigen::Index size() const { return inputs.rows(); }
  Eigen::Index input_dim() const { return inputs.cols(); }
  Eigen::Index output_dim() const { return hyp.cols(); }
};

}  // namespace safepilco::core

#endif  // SAFEPILCO_CORE_GP_POSTERIOR_H_
