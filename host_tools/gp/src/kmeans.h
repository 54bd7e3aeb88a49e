// Inducing-input initialisation for FITC.
#ifndef SAFEPILCO_GP_SRC_KMEANS_H_
#define SAFEPILCO_GP_SRC_KMEANS_H_

#include <Eigen/Dense>

#include "safepilco/envs/random.h"

namespace safepilco::gp::detail {

// M centres of the rows of X: k-means++ seeding, then `iterations` Lloyd steps (an empty cluster
// keeps its centre). Deterministic for a given rng state.
Eigen::MatrixXd kmeans_centres(const Eigen::MatrixXd& X, Eigen::Index M, int iterations, envs::Rng& rng);

// M distinct rows of X drawn without replacement (partial Fisher-Yates).
Eigen::MatrixXd random_rows(const Eigen::MatrixXd& X, Eigen::Index M, envs::Rng& rng);

}  // namespace safepilco::gp::detail

#endif  // SAFEPILCO_GP_SRC_KMEANS_H_
