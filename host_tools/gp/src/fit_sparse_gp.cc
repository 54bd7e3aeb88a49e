#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "fit_common.h"
#include "fitc.h"
#include "kmeans.h"
#include "safepilco/envs/random.h"
#include "safepilco/gp/errors.h"
#include "safepilco/gp/fit.h"
#include "safepilco/gp/training_data.h"

namespace safepilco::gp {
namespace {

constexpr std::uint64_t kInducingStream = 0x1d0ce5ULL;

void validate_sparse_options(const SparseFitOptions& o, Eigen::Index input_dim) {
  if (o.inducing) {
    if (o.inducing->rows() < 1 || o.inducing->cols() != input_dim) {
      throw InvalidOptionError("SparseFitOptions.inducing must be M x " + std::to_string(input_dim) + " with M >= 1");
    }
    require_finite(*o.inducing, "inducing inputs");
  } else if (o.num_inducing < 1) {
    throw InvalidOptionError("SparseFitOptions.num_inducing must be >= 1");
  }
  if (!(std::isfinite(o.ridge) && o.ridge >= 0)) {
    throw InvalidOptionError("SparseFitOptions.ridge must be finite and >= 0");
  }
  if (o.kmeans_iterations < 0) {
    throw InvalidOptionError("SparseFitOptions.kmeans_iterations must be >= 0");
  }
}

// Initial inducing inputs in fitting coordinates. Clustering runs on standardised inputs so that
// no input dimension dominates the distances.
Eigen::MatrixXd initial_inducing(const Eigen::MatrixXd& X, const SparseFitOptions& o, const detail::Standardiser& in) {
  if (o.inducing) return in.to_fit(*o.inducing);
  const Eigen::Index M = o.num_inducing;
  if (M >= X.rows()) return X;
  const detail::Standardiser cluster = detail::make_standardiser(X, true);
  const Eigen::MatrixXd Xc = cluster.to_fit(X);
  envs::Rng rng(envs::derive_seed(o.base.seed, kInducingStream, 0));
  const Eigen::MatrixXd C = o.init == InducingInit::kKMeans ? detail::kmeans_centres(Xc, M, o.kmeans_iterations, rng)
                                                            : detail::random_rows(Xc, M, rng);
  return cluster.to_raw(C);
}

// Hyperparameters of every output and the shared inducing inputs, optimised as one problem.
struct JointResult {
  std::vector<Eigen::VectorXd> h;
  Eigen::MatrixXd Z;
  optimiser::Result runs;
  std::vector<double> output_objective;
  std::vector<int> failures;
};

JointResult fit_joint(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, const Eigen::MatrixXd& Z0,
                      const SparseFitOptions& so, const std::vector<detail::HyperTransform>& transforms,
                      const detail::Standardiser& in, const detail::Standardiser& out) {
  const FitOptions& options = so.base;
  const Eigen::Index E = Y.cols();
  const Eigen::Index M = Z0.rows();
  const Eigen::Index F = X.cols();
  std::vector<Eigen::Index> offset(static_cast<std::size_t>(E) + 1, 0);
  for (Eigen::Index a = 0; a < E; ++a) {
    offset[static_cast<std::size_t>(a) + 1] =
        offset[static_cast<std::size_t>(a)] + transforms[static_cast<std::size_t>(a)].size();
  }
  const Eigen::Index nz = offset.back();
  const auto block = [&](Eigen::Index a) {
    return std::pair(offset[static_cast<std::size_t>(a)], transforms[static_cast<std::size_t>(a)].size());
  };
  const auto inducing_of = [&](const Eigen::VectorXd& theta) {
    return Eigen::Map<const Eigen::MatrixXd>(theta.data() + nz, M, F).eval();
  };

  JointResult result;
  result.failures.assign(static_cast<std::size_t>(E), 0);
  result.output_objective.assign(static_cast<std::size_t>(E), 0.0);
  std::vector<double> term(static_cast<std::size_t>(E));
  std::vector<Eigen::VectorXd> grad_u(static_cast<std::size_t>(E));
  std::vector<Eigen::MatrixXd> grad_z(static_cast<std::size_t>(E));
  std::vector<detail::FitcWorkspace> workspaces(static_cast<std::size_t>(E));

  const optimiser::LossFunction f = [&](const Eigen::VectorXd& theta, Eigen::VectorXd& grad) {
    const Eigen::MatrixXd Z = inducing_of(theta);
    detail::parallel_for_outputs(E, detail::thread_count(options), [&](Eigen::Index a) {
      const auto [start, size] = block(a);
      const auto& transform = transforms[static_cast<std::size_t>(a)];
      const Eigen::VectorXd u = theta.segment(start, size);
      const Eigen::VectorXd h = transform.to_log_hyp(u);
      auto& g = grad_u[static_cast<std::size_t>(a)];
      g.setZero(size);
      if (!h.allFinite()) {
        term[static_cast<std::size_t>(a)] = std::numeric_limits<double>::infinity();
        return;
      }
      const detail::FitcEval e = detail::fitc_nlml(X, Y.col(a), Z, h, so.ridge, &options.jitter, true, true,
                                                   workspaces[static_cast<std::size_t>(a)]);
      result.failures[static_cast<std::size_t>(a)] += e.failures;
      term[static_cast<std::size_t>(a)] =
          detail::penalised_objective(transform, {e.ok, e.nlml, e.dnlml_dh, e.failures}, u, g);
      grad_z[static_cast<std::size_t>(a)] = e.ok ? e.dnlml_dZ : Eigen::MatrixXd::Zero(M, F);
    });
    // Sum in output order, so the result does not depend on the thread count.
    double total = 0.0;
    Eigen::MatrixXd gz = Eigen::MatrixXd::Zero(M, F);
    for (Eigen::Index a = 0; a < E; ++a) {
      const auto [start, size] = block(a);
      total += term[static_cast<std::size_t>(a)];
      grad.segment(start, size) = grad_u[static_cast<std::size_t>(a)];
      gz += grad_z[static_cast<std::size_t>(a)];
    }
    Eigen::Map<Eigen::MatrixXd>(grad.data() + nz, M, F) = gz;
    return total;
  };
  const auto start = [&](int run) {
    Eigen::VectorXd theta(nz + M * F);
    for (Eigen::Index a = 0; a < E; ++a) {
      const auto [begin, size] = block(a);
      const Eigen::VectorXd h0 = detail::default_log_hyp(X, Y.col(a));
      theta.segment(begin, size) =
          transforms[static_cast<std::size_t>(a)].from_log_hyp(detail::run_start_log_hyp(options, run, a, h0, in, out));
    }
    Eigen::Map<Eigen::MatrixXd>(theta.data() + nz, M, F) = Z0;
    return theta;
  };
  result.runs = optimiser::minimise(f, start(0), start, detail::optimiser_options(options));
  if (!std::isfinite(result.runs.loss)) {
    throw FactorisationError("sparse GP: the objective could not be evaluated at any start point");
  }
  result.Z = inducing_of(result.runs.x);
  Eigen::VectorXd scratch(result.runs.x.size());
  f(result.runs.x, scratch);  // per-output terms at the best point
  for (Eigen::Index a = 0; a < E; ++a) {
    const auto [begin, size] = block(a);
    result.h.push_back(transforms[static_cast<std::size_t>(a)].to_log_hyp(result.runs.x.segment(begin, size)));
    result.output_objective[static_cast<std::size_t>(a)] = term[static_cast<std::size_t>(a)];
  }
  return result;
}

}  // namespace

FittedGp fit_sparse_gp(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets, const SparseFitOptions& so) {
  const auto t0 = std::chrono::steady_clock::now();
  const FitOptions& options = so.base;
  validate_training_data(inputs, targets);
  const Eigen::Index F = inputs.cols();
  const Eigen::Index E = targets.cols();
  detail::validate_fit_options(options, F, E);
  validate_sparse_options(so, F);
  const detail::Standardiser in = detail::make_standardiser(inputs, options.normalise_inputs);
  const detail::Standardiser out = detail::make_standardiser(targets, options.normalise_targets);
  const Eigen::MatrixXd X = in.to_fit(inputs);
  const Eigen::MatrixXd Y = out.to_fit(targets);
  const Eigen::MatrixXd Z0 = initial_inducing(X, so, in);
  std::vector<detail::HyperTransform> transforms;
  for (Eigen::Index a = 0; a < E; ++a) transforms.push_back(detail::make_transform(options, F, a, out.scale(a)));

  FittedGp fitted;
  fitted.report.outputs.resize(static_cast<std::size_t>(E));
  std::vector<Eigen::VectorXd> h(static_cast<std::size_t>(E));
  std::vector<int> failures(static_cast<std::size_t>(E), 0);
  Eigen::MatrixXd Z = Z0;
  if (so.optimise_inducing) {
    JointResult joint = fit_joint(X, Y, Z0, so, transforms, in, out);
    Z = joint.Z;
    h = joint.h;
    failures = joint.failures;
    for (Eigen::Index a = 0; a < E; ++a) {
      OutputFitReport& report = fitted.report.outputs[static_cast<std::size_t>(a)];
      detail::report_runs(joint.runs, &report);
      report.objective = joint.output_objective[static_cast<std::size_t>(a)];
    }
  } else {
    detail::parallel_for_outputs(E, detail::thread_count(options), [&](Eigen::Index a) {
      const Eigen::VectorXd y = Y.col(a);
      detail::FitcWorkspace ws;
      const auto nlml_at = [&](const Eigen::VectorXd& hh) {
        const detail::FitcEval e = detail::fitc_nlml(X, y, Z0, hh, so.ridge, &options.jitter, true, false, ws);
        return detail::NlmlAtHyp{e.ok, e.nlml, e.dnlml_dh, e.failures};
      };
      detail::OutputResult fit = detail::fit_output(options, a, transforms[static_cast<std::size_t>(a)],
                                                    detail::default_log_hyp(X, y), in, out, nlml_at);
      detail::report_runs(fit.runs, &fitted.report.outputs[static_cast<std::size_t>(a)]);
      h[static_cast<std::size_t>(a)] = fit.h;
      failures[static_cast<std::size_t>(a)] = fit.failures;
    });
  }

  core::GpPosterior& post = fitted.posterior;
  post.inputs = Z;
  post.hyp.resize(F + 2, E);
  post.beta.resize(Z.rows(), E);
  post.iK.resize(static_cast<std::size_t>(E));
  detail::parallel_for_outputs(E, detail::thread_count(options), [&](Eigen::Index a) {
    const auto i = static_cast<std::size_t>(a);
    const detail::FitcFactor factor = detail::fitc_factorise(X, Y.col(a), Z, h[i], so.ridge, &options.jitter);
    if (!factor.ok) {
      throw FactorisationError("output " + std::to_string(a) +
                               ": the FITC factorisation failed at the fitted hyperparameters, even "
                               "with the largest allowed jitter on K_mm");
    }
    OutputFitReport& report = fitted.report.outputs[i];
    detail::FitcWorkspace ws;
    report.nlml = detail::fitc_nlml(X, Y.col(a), Z, h[i], so.ridge, &options.jitter, false, false, ws).nlml;
    report.jitter = factor.jitter;
    report.cholesky_failures = failures[i] + factor.failures;
    post.hyp.col(a) = h[i];
    post.beta.col(a) = factor.beta;
    post.iK[i] = factor.iK;
  });
  detail::fold_to_raw(in, out, &post);
  fitted.report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return fitted;
}

}  // namespace safepilco::gp
