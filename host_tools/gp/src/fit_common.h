// What the full and the sparse fits share: option checks, per-output parameter transforms, start
// points, the penalised objective and the optimiser's settings and report for a fit.
#ifndef SAFEPILCO_GP_SRC_FIT_COMMON_H_
#define SAFEPILCO_GP_SRC_FIT_COMMON_H_

#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

#include "hyper_transform.h"
#include "normalisation.h"
#include "safepilco/gp/fit.h"
#include "safepilco/optimiser/minimise.h"

namespace safepilco::gp::detail {

// Throws InvalidOptionError naming the bad option.
void validate_fit_options(const FitOptions& options, Eigen::Index input_dim, Eigen::Index outputs);

// Transform of output a in fitting coordinates (a fixed raw noise is divided by s_y^2).
HyperTransform make_transform(const FitOptions& options, Eigen::Index input_dim, Eigen::Index a, double target_scale);

// train.m's initialisation for one output: log std(X), log std(y), log(std(y) / 10).
Eigen::VectorXd default_log_hyp(const Eigen::MatrixXd& X, const Eigen::VectorXd& y);

// Fitting-coordinate log hyperparameters where run `run` of output a starts.
Eigen::VectorXd run_start_log_hyp(const FitOptions& options, int run, Eigen::Index a, const Eigen::VectorXd& default_h,
                                  const Standardiser& in, const Standardiser& out);

// Evaluations per line search of a fit (matlab_train too): the hyperparameter objective is cheap
// next to a policy's, so the search may look further before giving up.
inline constexpr int kFitLineSearch = 40;

// The optimiser's settings for a fit: 1 + restarts runs, the fit's limits and tolerances.
optimiser::Options optimiser_options(const FitOptions& options);
int thread_count(const FitOptions& options);

// nlml and its gradient in MATLAB log hyperparameters at h.
struct NlmlAtHyp {
  bool ok = false;
  double nlml = 0;
  Eigen::VectorXd dnlml_dh;
  int failures = 0;
};

// nlml(h(u)) - log prior(u) and its u-gradient (+inf if nlml cannot be evaluated).
double penalised_objective(const HyperTransform& transform, const NlmlAtHyp& eval, const Eigen::VectorXd& u,
                           Eigen::Ref<Eigen::VectorXd> grad_u);

// One output fitted on its own: best of 1 + restarts runs of the penalised objective built from
// `nlml_at` (nlml and gradient at MATLAB log hyperparameters h, fitting coordinates).
struct OutputResult {
  Eigen::VectorXd h;  // best log hyperparameters, fitting coordinates
  optimiser::Result runs;
  int failures = 0;  // Cholesky failures over all evaluations
};
OutputResult fit_output(const FitOptions& options, Eigen::Index a, const HyperTransform& transform,
                        const Eigen::VectorXd& default_h, const Standardiser& in, const Standardiser& out,
                        const std::function<NlmlAtHyp(const Eigen::VectorXd&)>& nlml_at);

// Fills the parts of an output's report that come from its runs.
void report_runs(const optimiser::Result& runs, OutputFitReport* report);

// Runs fn(a) for a = 0..count-1 on up to `threads` OpenMP threads; rethrows the first exception
// (lowest a) after all have finished.
void parallel_for_outputs(Eigen::Index count, int threads, const std::function<void(Eigen::Index)>& fn);

}  // namespace safepilco::gp::detail

#endif  // SAFEPILCO_GP_SRC_FIT_COMMON_H_
