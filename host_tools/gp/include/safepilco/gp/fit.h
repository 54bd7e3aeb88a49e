// MAP fitting of a multi-output GP dynamics model: one ARD squared-exponential GP per output,
// hyperparameters by L-BFGS (LBFGSpp) on the negative log marginal likelihood minus the log of
// the reference's Gamma priors. Full GP (fit_gp) and FITC sparse GP (fit_sparse_gp); both return
// a core::GpPosterior in raw coordinates, ready for moment matching.
//
// Parameterisation: every positive hyperparameter theta (lengthscale l, signal variance sf^2,
// noise variance sn^2) is theta = softplus(u) (+ the noise floor for sn^2), optimised over the
// unconstrained u as the Python reference does (GPflow). Priors are evaluated on theta, without a
// Jacobian term, and only for trained parameters (a fixed noise has no prior).
#ifndef SAFEPILCO_GP_FIT_H_
#define SAFEPILCO_GP_FIT_H_

#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "safepilco/core/gp_posterior.h"

namespace safepilco::gp {

// Gamma(shape, rate) prior: log p(x) = shape log rate - lgamma(shape) + (shape-1) log x - rate x.
struct GammaPrior {
  double shape;
  double rate;
};

// The reference's priors (algorithm.md section 2.4).
struct HyperPriors {
  bool enabled = true;
  GammaPrior lengthscale{1.1, 0.1};
  GammaPrior signal_variance{1.5, 0.5};
  GammaPrior noise_variance{1.2, 20.0};
};

// Cholesky failure handling: try K + sn^2 I first; on failure add jitter = initial * mean(diag)
// and multiply it by `factor` after each further failure, at most `max_attempts` times.
struct JitterPolicy {
  double initial = 1e-10;
  double factor = 10.0;
  int max_attempts = 10;
};

struct FitOptions {
  HyperPriors priors;
  // Lower bound on the trained noise variance, in fitting coordinates (GPflow: 1e-6).
  double noise_variance_floor = 1e-6;
  // Per output: a fixed noise variance (raw target units, > 0) or nullopt to train it. Empty: all
  // trained. Otherwise it must have one entry per output.
  std::vector<std::optional<double>> fixed_noise_variance;
  // Standardise inputs / targets (column mean 0, sample std 1) before fitting. Priors, the noise
  // floor and restarts then act in standardised units; the posterior is folded back to raw units.
  bool normalise_inputs = false;
  bool normalise_targets = false;
  // Total runs per output = 1 + restarts; the run with the lowest objective is kept.
  int restarts = 1;
  // Restart r > 0 starts from the run-0 start with each log hyperparameter perturbed by
  // restart_spread * N(0, 1).
  double restart_spread = 0.5;
  // Optional explicit start points, raw coordinates, MATLAB layout ((D+2) x E): run k uses
  // start_hyp[k] when present (a warm start from the previous model's posterior.hyp, say). Without
  // one, run 0 starts from train.m's initialisation in fitting coordinates: l = std(inputs),
  // sf = std(targets), sn = sf / 10 (a zero std counts as 1).
  std::vector<Eigen::MatrixXd> start_hyp;
  int max_iterations = 300;          // L-BFGS iterations per run
  double gradient_tolerance = 1e-5;  // stop when |grad| <= tol (absolute, unconstrained coords)
  double relative_ftol = 1e-10;      // stop when the objective decrease is this small (relative)
  JitterPolicy jitter;
  std::uint64_t seed = 0;
  int threads = 0;  // OpenMP threads over outputs; 0 = OpenMP default. Results do not depend on it.
};

// What happened while fitting one output. For a FITC fit that optimises the shared inducing
// inputs, the runs are those of the joint problem: run_objectives, best_run, iterations and
// evaluations are then the same for every output, and `objective` is this output's term.
struct OutputFitReport {
  double nlml = 0;            // negative log marginal likelihood at the result, fitting coordinates
  double objective = 0;       // nlml - log prior: the minimised value
  double jitter = 0;          // extra diagonal added for the final factorisation (0 if none was needed)
  int cholesky_failures = 0;  // failed Cholesky attempts over the whole fit (escalation steps)
  int iterations = 0;         // L-BFGS iterations over all runs
  int evaluations = 0;        // objective evaluations over all runs
  int best_run = 0;
  std::vector<double> run_objectives;  // final objective of each run, in run order
  std::vector<std::string> warnings;   // e.g. a run whose line search stopped early
};

struct FitReport {
  std::vector<OutputFitReport> outputs;
  double seconds = 0;  // wall time of the fit
};

struct FittedGp {
  core::GpPosterior posterior;  // raw coordinates; hyp's noise row includes the final jitter
  FitReport report;
};

// Full GP. inputs n x F, targets n x E. Throws InvalidDataError / InvalidOptionError.
FittedGp fit_gp(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets, const FitOptions& options = {});

// How FITC inducing inputs are initialised (in standardised input coordinates).
enum class InducingInit {
  kKMeans,        // k-means++ seeding then Lloyd iterations, seeded
  kRandomSubset,  // M distinct training inputs drawn without replacement, seeded
};

struct SparseFitOptions {
  FitOptions base;
  int num_inducing = 100;  // M; M >= n uses the n training inputs themselves
  InducingInit init = InducingInit::kKMeans;
  int kmeans_iterations = 30;
  // Optimise the shared inducing inputs jointly with every output's hyperparameters. When false,
  // only hyperparameters are optimised and the outputs are fitted independently.
  bool optimise_inducing = true;
  // Optional explicit inducing inputs (M x F, raw coordinates); overrides `init` and num_inducing.
  std::optional<Eigen::MatrixXd> inducing;
  double ridge = 1e-6;  // on K_mm, in fitting coordinates (MATLAB gp1.m: 1e-6)
};

// FITC sparse GP with inducing inputs shared by all outputs. posterior.inputs are the inducing
// inputs (raw coordinates), beta / iK the gp1.m factorisation (see matlab_fitc_posterior).
FittedGp fit_sparse_gp(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                       const SparseFitOptions& options = {});

// Point predictions of a posterior at deterministic inputs X (k x F, raw coordinates): mean (k x E)
// including target_offset, and latent variance sf^2 - k' iK k (k x E, no noise).
struct PointPrediction {
  Eigen::MatrixXd mean;
  Eigen::MatrixXd variance;
};
PointPrediction predict_points(const core::GpPosterior& posterior, const Eigen::MatrixXd& X);

}  // namespace safepilco::gp

#endif  // SAFEPILCO_GP_FIT_H_
