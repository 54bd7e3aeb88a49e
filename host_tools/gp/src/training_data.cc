#include "safepilco/gp/training_data.h"

#include <cmath>
#include <sstream>

#include "safepilco/gp/errors.h"

namespace safepilco::gp {
namespace {

std::string shape(const Eigen::MatrixXd& m) {
  std::ostringstream s;
  s << m.rows() << "x" << m.cols();
  return s.str();
}

}  // namespace

void require_finite(const Eigen::MatrixXd& m, const std::string& what) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      const double v = m(i, j);
      if (!std::isfinite(v)) {
        std::ostringstream s;
        s << what << " contain " << (std::isnan(v) ? "NaN" : "Inf") << " at row " << i << ", column " << j;
        throw InvalidDataError(s.str());
      }
    }
  }
}

void validate_training_data(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets) {
  if (inputs.rows() == 0 || inputs.cols() == 0 || targets.cols() == 0) {
    throw InvalidDataError("GP training data is empty (inputs " + shape(inputs) + ", targets " + shape(targets) + ")");
  }
  if (inputs.rows() != targets.rows()) {
    throw InvalidDataError("GP inputs (" + shape(inputs) + ") and targets (" + shape(targets) +
                           ") have different numbers of rows");
  }
  require_finite(inputs, "GP training inputs");
  require_finite(targets, "GP training targets");
}

TrainingData make_dynamics_data(const Eigen::MatrixXd& states, const Eigen::MatrixXd& controls,
                                const Eigen::MatrixXd& next_states) {
  if (states.rows() != controls.rows() || states.rows() != next_states.rows() || states.cols() != next_states.cols()) {
    throw InvalidDataError("dynamics data shapes do not match: states " + shape(states) + ", controls " +
                           shape(controls) + ", next states " + shape(next_states));
  }
  require_finite(states, "states");
  require_finite(controls, "controls");
  require_finite(next_states, "next states");
  TrainingData data;
  data.inputs.resize(states.rows(), states.cols() + controls.cols());
  data.inputs << states, controls;
  data.targets = next_states - states;
  validate_training_data(data.inputs, data.targets);
  return data;
}

}  // namespace safepilco::gp
