// Fitting the GP dynamics model on the transition data (planning coordinates).
#ifndef SAFEPILCO_LEARN_SRC_MODEL_FIT_H_
#define SAFEPILCO_LEARN_SRC_MODEL_FIT_H_

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "safepilco/core/gp_posterior.h"
#include "safepilco/envs/dataset.h"
#include "safepilco/learn/task.h"
#include "safepilco/learn/trainer.h"

namespace safepilco::learn::detail {

struct FittedModel {
  core::GpPosterior posterior;
  Eigen::MatrixXd inducing;  // empty for a full GP
  ModelFitLog log;
};

// MAP fit (coregp) with the task's restarts, iterations, fixed noise and FITC choice; warm start
// from `warm_hyp` when it has the right shape.
FittedModel fit_dynamics(const envs::TransitionDataset& data, const TaskConfig& task, const Eigen::MatrixXd& warm_hyp,
                         std::uint64_t seed);

// The posterior for known hyperparameters (resuming without a refit).
core::GpPosterior rebuild_dynamics(const envs::TransitionDataset& data, const Eigen::MatrixXd& hyp,
                                   const Eigen::MatrixXd& inducing);

// Root-mean-square error per output of the posterior mean on transitions (x, u) -> x_next - x.
std::vector<double> prediction_rmse(const core::GpPosterior& model, const Eigen::MatrixXd& x, const Eigen::MatrixXd& u,
                                    const Eigen::MatrixXd& x_next);

}  // namespace safepilco::learn::detail

#endif  // SAFEPILCO_LEARN_SRC_MODEL_FIT_H_
