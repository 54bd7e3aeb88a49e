#include <string>

#include "safepilco/core/gp_factorisation.h"
#include "safepilco/gp/errors.h"
#include "safepilco/gp/fit.h"
#include "safepilco/gp/training_data.h"

namespace safepilco::gp {

PointPrediction predict_points(const core::GpPosterior& posterior, const Eigen::MatrixXd& X) {
  const Eigen::Index D = posterior.input_dim();
  const Eigen::Index E = posterior.output_dim();
  if (X.cols() != D) {
    throw InvalidDataError("predict_points: test inputs have " + std::to_string(X.cols()) + " columns, the GP has " +
                           std::to_string(D) + " inputs");
  }
  require_finite(X, "test inputs");
  PointPrediction out{Eigen::MatrixXd(X.rows(), E), Eigen::MatrixXd(X.rows(), E)};
  for (Eigen::Index a = 0; a < E; ++a) {
    const Eigen::VectorXd log_l = posterior.hyp.col(a).head(D);
    const double sf2 = std::exp(2.0 * posterior.hyp(D, a));
    const Eigen::MatrixXd k =
        core::se_kernel(core::scale_inputs(X, log_l), core::scale_inputs(posterior.inputs, log_l), sf2);
    out.mean.col(a) = (k * posterior.beta.col(a)).array() + posterior.target_offset(a);
    out.variance.col(a) = sf2 - (k * posterior.iK[static_cast<std::size_t>(a)]).cwiseProduct(k).rowwise().sum().array();
  }
  return out;
}

}  // namespace safepilco::gp
