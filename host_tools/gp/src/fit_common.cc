#include "fit_common.h"

#include <cmath>
#include <exception>
#include <limits>
#include <sstream>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "safepilco/envs/random.h"
#include "safepilco/gp/errors.h"

namespace safepilco::gp::detail {
namespace {

void require(bool ok, const std::string& message) {
  if (!ok) throw InvalidOptionError(message);
}

}  // namespace

void validate_fit_options(const FitOptions& o, Eigen::Index input_dim, Eigen::Index outputs) {
  require(o.restarts >= 0, "FitOptions.restarts must be >= 0");
  require(o.max_iterations >= 1, "FitOptions.max_iterations must be >= 1");
  require(std::isfinite(o.noise_variance_floor) && o.noise_variance_floor >= 0,
          "FitOptions.noise_variance_floor must be finite and >= 0");
  require(std::isfinite(o.restart_spread) && o.restart_spread >= 0,
          "FitOptions.restart_spread must be finite and >= 0");
  require(o.gradient_tolerance >= 0 && o.relative_ftol >= 0, "FitOptions tolerances must be >= 0");
  require(o.jitter.initial > 0 && o.jitter.factor > 1 && o.jitter.max_attempts >= 0,
          "FitOptions.jitter needs initial > 0, factor > 1, max_attempts >= 0");
  const HyperPriors& p = o.priors;
  for (const GammaPrior& g : {p.lengthscale, p.signal_variance, p.noise_variance}) {
    require(g.shape > 0 && g.rate > 0, "Gamma priors need shape > 0 and rate > 0");
  }
  require(
      o.fixed_noise_variance.empty() || static_cast<Eigen::Index>(o.fixed_noise_variance.size()) == outputs,
      "FitOptions.fixed_noise_variance must be empty or have one entry per output (" + std::to_string(outputs) + ")");
  for (std::size_t a = 0; a < o.fixed_noise_variance.size(); ++a) {
    const auto& v = o.fixed_noise_variance[a];
    require(!v || (std::isfinite(*v) && *v > 0),
            "fixed noise variance of output " + std::to_string(a) +
                " must be finite and > 0 (for noise-free data use a tiny value: jitter "
                "escalation handles a singular K)");
  }
  for (std::size_t k = 0; k < o.start_hyp.size(); ++k) {
    const Eigen::MatrixXd& h = o.start_hyp[k];
    std::ostringstream s;
    s << "FitOptions.start_hyp[" << k << "] must be finite with shape " << input_dim + 2 << "x" << outputs << " (is "
      << h.rows() << "x" << h.cols() << ")";
    require(h.rows() == input_dim + 2 && h.cols() == outputs && h.allFinite(), s.str());
  }
}

HyperTransform make_transform(const FitOptions& options, Eigen::Index input_dim, Eigen::Index a, double target_scale) {
  double fixed = -1.0;
  if (!options.fixed_noise_variance.empty()) {
    const auto& v = options.fixed_noise_variance[static_cast<std::size_t>(a)];
    if (v) fixed = *v / (target_scale * target_scale);
  }
  return HyperTransform(input_dim, fixed, options.noise_variance_floor, options.priors);
}

Eigen::VectorXd default_log_hyp(const Eigen::MatrixXd& X, const Eigen::VectorXd& y) {
  const Eigen::Index D = X.cols();
  Eigen::VectorXd h(D + 2);
  h.head(D) = column_std(X).transpose().array().log();
  const double sy = column_std(y)(0);
  h(D) = std::log(sy);
  h(D + 1) = std::log(sy / 10.0);
  return h;
}

Eigen::VectorXd run_start_log_hyp(const FitOptions& options, int run, Eigen::Index a, const Eigen::VectorXd& default_h,
                                  const Standardiser& in, const Standardiser& out) {
  const auto start_of = [&](int k) -> Eigen::VectorXd {
    if (k < static_cast<int>(options.start_hyp.size())) {
      return log_hyp_to_fit(in, out, a, options.start_hyp[static_cast<std::size_t>(k)].col(a));
    }
    return default_h;
  };
  Eigen::VectorXd h = start_of(run);
  if (run > 0 && run >= static_cast<int>(options.start_hyp.size())) {
    h = start_of(0);
    envs::Rng rng(envs::derive_seed(options.seed, static_cast<std::uint64_t>(a), static_cast<std::uint64_t>(run)));
    for (Eigen::Index i = 0; i < h.size(); ++i) h(i) += options.restart_spread * rng.normal();
  }
  return h;
}

optimiser::Options optimiser_options(const FitOptions& options) {
  optimiser::Options o;
  o.runs = 1 + options.restarts;
  o.max_iterations = options.max_iterations;
  o.gradient_tolerance = options.gradient_tolerance;
  o.relative_ftol = options.relative_ftol;
  o.max_line_search = kFitLineSearch;
  return o;
}

int thread_count(const FitOptions& options) {
#ifdef _OPENMP
  return options.threads > 0 ? options.threads : omp_get_max_threads();
#else
  (void)options;
  return 1;
#endif
}

double penalised_objective(const HyperTransform& transform, const NlmlAtHyp& eval, const Eigen::VectorXd& u,
                           Eigen::Ref<Eigen::VectorXd> grad_u) {
  grad_u.setZero();
  if (!eval.ok) return std::numeric_limits<double>::infinity();
  transform.pull_back(u, eval.dnlml_dh, grad_u);
  return eval.nlml + transform.negative_log_prior(u, grad_u);
}

OutputResult fit_output(const FitOptions& options, Eigen::Index a, const HyperTransform& transform,
                        const Eigen::VectorXd& default_h, const Standardiser& in, const Standardiser& out,
                        const std::function<NlmlAtHyp(const Eigen::VectorXd&)>& nlml_at) {
  OutputResult result;
  const optimiser::LossFunction f = [&](const Eigen::VectorXd& u, Eigen::VectorXd& grad) {
    const Eigen::VectorXd h = transform.to_log_hyp(u);
    if (!h.allFinite()) {
      grad.setZero();
      return std::numeric_limits<double>::infinity();
    }
    const NlmlAtHyp eval = nlml_at(h);
    result.failures += eval.failures;
    return penalised_objective(transform, eval, u, grad);
  };
  const auto start = [&](int run) {
    return transform.from_log_hyp(run_start_log_hyp(options, run, a, default_h, in, out));
  };
  result.runs = optimiser::minimise(f, start(0), start, optimiser_options(options));
  if (!std::isfinite(result.runs.loss)) {
    throw FactorisationError("output " + std::to_string(a) +
                             ": the GP objective could not be evaluated at any start point");
  }
  result.h = transform.to_log_hyp(result.runs.x);
  return result;
}

void report_runs(const optimiser::Result& runs, OutputFitReport* report) {
  report->objective = runs.loss;
  report->iterations = runs.iterations;
  report->evaluations = runs.evaluations;
  report->best_run = runs.best_run;
  report->run_objectives.clear();
  report->warnings = runs.failures;
  for (std::size_t run = 0; run < runs.runs.size(); ++run) {
    report->run_objectives.push_back(runs.runs[run].best_loss);
    if (!runs.runs[run].stopped_normally())
      report->warnings.push_back("run " + std::to_string(run) + ": " + runs.runs[run].stop_reason);
  }
}

void parallel_for_outputs(Eigen::Index count, int threads, const std::function<void(Eigen::Index)>& fn) {
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(count));
#ifdef _OPENMP
#pragma omp parallel for schedule(static, 1) num_threads(threads)
#else
  (void)threads;
#endif
  for (Eigen::Index a = 0; a < count; ++a) {
    try {
      fn(a);
    } catch (...) {
      errors[static_cast<std::size_t>(a)] = std::current_exception();
    }
  }
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace safepilco::gp::detail
