#include "model_fit.h"

#include <chrono>
#include <cmath>

#include "safepilco/core/gp_factorisation.h"
#include "safepilco/gp/fit.h"
#include "safepilco/gp/matlab_gp.h"

namespace safepilco::learn::detail {

FittedModel fit_dynamics(const envs::TransitionDataset& data, const TaskConfig& task, const Eigen::MatrixXd& warm_hyp,
                         std::uint64_t seed) {
  const auto start = std::chrono::steady_clock::now();
  const Eigen::MatrixXd inputs = data.inputs(), targets = data.targets();
  gp::FitOptions options;
  options.restarts = task.model_restarts;
  options.max_iterations = task.model_maxiter;
  options.seed = seed;
  if (task.fixed_noise)
    options.fixed_noise_variance.assign(static_cast<std::size_t>(targets.cols()), *task.fixed_noise);
  if (warm_hyp.rows() == inputs.cols() + 2 && warm_hyp.cols() == targets.cols()) options.start_hyp = {warm_hyp};
  gp::FittedGp fitted;
  FittedModel out;
  if (task.inducing_points > 0 && task.inducing_points < inputs.rows()) {
    gp::SparseFitOptions sparse;
    sparse.base = options;
    sparse.num_inducing = task.inducing_points;
    fitted = gp::fit_sparse_gp(inputs, targets, sparse);
    out.inducing = fitted.posterior.inputs;
  } else {
    fitted = gp::fit_gp(inputs, targets, options);
  }
  out.posterior = std::move(fitted.posterior);
  ModelFitLog& log = out.log;
  log.refitted = true;
  log.data_points = static_cast<int>(inputs.rows());
  const Eigen::Index F = inputs.cols();
  for (Eigen::Index e = 0; e < out.posterior.hyp.cols(); ++e) {
    const gp::OutputFitReport& r = fitted.report.outputs[static_cast<std::size_t>(e)];
    log.nlml.push_back(r.nlml);
    log.jitter.push_back(r.jitter);
    log.cholesky_failures += r.cholesky_failures;
    log.signal_std.push_back(std::exp(out.posterior.hyp(F, e)));
    log.noise_std.push_back(std::exp(out.posterior.hyp(F + 1, e)));
  }
  log.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

core::GpPosterior rebuild_dynamics(const envs::TransitionDataset& data, const Eigen::MatrixXd& hyp,
                                   const Eigen::MatrixXd& inducing) {
  if (inducing.size() > 0) return gp::matlab_fitc_posterior(data.inputs(), data.targets(), hyp, inducing);
  return core::full_gp_posterior(data.inputs(), data.targets(), hyp);
}

std::vector<double> prediction_rmse(const core::GpPosterior& model, const Eigen::MatrixXd& x, const Eigen::MatrixXd& u,
                                    const Eigen::MatrixXd& x_next) {
  if (x.rows() == 0) return {};
  Eigen::MatrixXd inputs(x.rows(), x.cols() + u.cols());
  inputs << x, u;
  const Eigen::MatrixXd error = gp::predict_points(model, inputs).mean - (x_next - x);
  std::vector<double> rmse;
  for (Eigen::Index e = 0; e < error.cols(); ++e) rmse.push_back(std::sqrt(error.col(e).squaredNorm() / error.rows()));
  return rmse;
}

}  // namespace safepilco::learn::detail
