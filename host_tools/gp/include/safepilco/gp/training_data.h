// Assembling and validating GP training data for a dynamics model.
#ifndef SAFEPILCO_GP_TRAINING_DATA_H_
#define SAFEPILCO_GP_TRAINING_DATA_H_

#include <Eigen/Dense>
#include <string>

namespace safepilco::gp {

// GP inputs (n x F) and targets (n x E), one row per transition.
struct TrainingData {
  Eigen::MatrixXd inputs;
  Eigen::MatrixXd targets;
};

// Rows of `states` (n x D), `controls` (n x U) and `next_states` (n x D) are transitions
// (x_t, u_t, x_{t+1}). Returns inputs [x_t, u_t] (n x (D+U)) and targets x_{t+1} - x_t (n x D),
// the difference-state convention of PILCO. Throws InvalidDataError on mismatched shapes or
// non-finite entries (the message names the matrix, row and column).
TrainingData make_dynamics_data(const Eigen::MatrixXd& states, const Eigen::MatrixXd& controls,
                                const Eigen::MatrixXd& next_states);

// Throws InvalidDataError unless `m` is finite everywhere; `what` names the matrix in the message.
void require_finite(const Eigen::MatrixXd& m, const std::string& what);

// Throws InvalidDataError unless inputs/targets are non-empty, finite and have the same rows.
void validate_training_data(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets);

}  // namespace safepilco::gp

#endif  // SAFEPILCO_GP_TRAINING_DATA_H_
