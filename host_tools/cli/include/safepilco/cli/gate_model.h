// The predictive gate's compact dynamics model for a blob v2 (docs/blob-format.md, "Model
// section"; docs/runtime.md, "Predictive gate"): a FITC sparse GP with M inducing inputs on the
// run's transitions, converted to the device's normalised float32 form, and how far its
// prediction is from the full GP's (the trainer's hyperparameters on all the run's data).
#ifndef SAFEPILCO_CLI_GATE_MODEL_H_
#define SAFEPILCO_CLI_GATE_MODEL_H_

#include <Eigen/Dense>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "safepilco/blob_contents.h"
#include "safepilco/core/gp_posterior.h"
#include "safepilco/learn/trainer.h"

namespace safepilco::cli {

// The device form (float32, blob order) with its own storage.
struct CompactModel {
  int state_dim = 0, action_dim = 0, points = 0;
  std::vector<float> input_mean, input_scale, target_mean, target_scale, inducing, lengthscales, signal_variance,
      noise_variance, beta, variance_factor;
  ModelDescription description() const;  // pointers into this object
};

// A posterior in planning coordinates (inputs [x~, u] with x~ = (x - norm_mean) / norm_std; empty
// norm vectors: raw) as the device form in raw coordinates. `data_inputs` (n x F, planning
// coordinates) gives the extra input standardisation that keeps float32 accurate.
CompactModel compact_model(const core::GpPosterior& sparse, const Eigen::VectorXd& norm_mean,
                           const Eigen::VectorXd& norm_std, const Eigen::MatrixXd& data_inputs);

// Double-precision prediction of the device form at raw (x, u): mean and variance of x_{t+1}
// per state dimension (the formulas of docs/blob-format.md, on the float32 values).
void compact_predict(const CompactModel& model, const double* x, const double* u, double* mean, double* variance);

struct GateModelReport {
  int points = 0;
  int data_points = 0;
  bool reused = false;  // the trainer's own FITC posterior (same M), not fitted for the export
  // Per state dimension, raw units, the compact model against the full GP on the run's data:
  std::vector<double> mean_rmse, mean_max_error, std_rmse;
  std::vector<double> target_std;  // std of x_{t+1} - x_t in the data, for scale
  nlohmann::json json() const;
};

struct ExportedGateModel {
  CompactModel model;
  GateModelReport report;
  core::GpPosterior sparse;  // the double-precision source of `model` (planning coordinates)
};

// Fits (or reuses) the M-point FITC model from a run's checkpoint. Throws CliError(kUsage) when M
// is not in 1 .. min(capacity, data points), CliError(kInputFile) when the run has no model yet.
ExportedGateModel build_gate_model(const learn::TrainingState& state, int points, std::uint64_t seed);

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_GATE_MODEL_H_
