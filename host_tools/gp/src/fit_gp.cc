#include <chrono>
#include <cmath>
#include <string>

#include "fit_common.h"
#include "full_gp.h"
#include "safepilco/gp/errors.h"
#include "safepilco/gp/fit.h"
#include "safepilco/gp/training_data.h"

namespace safepilco::gp {

FittedGp fit_gp(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets, const FitOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  validate_training_data(inputs, targets);
  const Eigen::Index n = inputs.rows();
  const Eigen::Index F = inputs.cols();
  const Eigen::Index E = targets.cols();
  detail::validate_fit_options(options, F, E);
  const detail::Standardiser in = detail::make_standardiser(inputs, options.normalise_inputs);
  const detail::Standardiser out = detail::make_standardiser(targets, options.normalise_targets);
  const Eigen::MatrixXd X = in.to_fit(inputs);
  const Eigen::MatrixXd Y = out.to_fit(targets);

  FittedGp fitted;
  core::GpPosterior& post = fitted.posterior;
  post.inputs = X;
  post.hyp.resize(F + 2, E);
  post.beta.resize(n, E);
  post.iK.resize(static_cast<std::size_t>(E));
  fitted.report.outputs.resize(static_cast<std::size_t>(E));

  detail::parallel_for_outputs(E, detail::thread_count(options), [&](Eigen::Index a) {
    const Eigen::VectorXd y = Y.col(a);
    const detail::HyperTransform transform = detail::make_transform(options, F, a, out.scale(a));
    detail::FullGpWorkspace ws;
    const auto nlml_at = [&](const Eigen::VectorXd& h) {
      const detail::FullGpEval e = detail::full_gp_nlml(X, y, h, &options.jitter, true, ws);
      return detail::NlmlAtHyp{e.ok, e.nlml, e.dnlml, e.failures};
    };
    detail::OutputResult fit =
        detail::fit_output(options, a, transform, detail::default_log_hyp(X, y), in, out, nlml_at);
    const detail::FullGpFactor factor = detail::full_gp_factorise(X, y, fit.h, &options.jitter);
    if (!factor.ok) {
      throw FactorisationError("output " + std::to_string(a) +
                               ": K + sn^2 I is not positive definite at the fitted "
                               "hyperparameters, even with the largest allowed jitter");
    }
    OutputFitReport& report = fitted.report.outputs[static_cast<std::size_t>(a)];
    detail::report_runs(fit.runs, &report);
    report.nlml = detail::full_gp_nlml(X, y, fit.h, &options.jitter, false, ws).nlml;
    report.jitter = factor.jitter;
    report.cholesky_failures = fit.failures + factor.failures;
    // The posterior is a GP with noise sn^2 + jitter: report that noise.
    fit.h(F + 1) = 0.5 * std::log(std::exp(2.0 * fit.h(F + 1)) + factor.jitter);
    post.hyp.col(a) = fit.h;
    post.beta.col(a) = factor.beta;
    post.iK[static_cast<std::size_t>(a)] = factor.iK;
  });
  detail::fold_to_raw(in, out, &post);
  fitted.report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return fitted;
}

}  // namespace safepilco::gp
