// Storage for the arrays a blob's policy and model carry, at this build's capacity, and the
// descriptions (blob_contents.h) that point into it: for code that makes a blob from values of
// its own (synthetic blobs for benchmarks and PIL firmware, tests) rather than from a trainer's
// arrays. Large at the default capacity (the model about 37 KB): keep it static, never on a
// device's stack.
#ifndef SAFEPILCO_BLOB_ARRAYS_H_
#define SAFEPILCO_BLOB_ARRAYS_H_

#include <cstdint>

#include "safepilco/blob_contents.h"
#include "safepilco/config.h"

namespace safepilco {

struct PolicyArrays {
  float input_mean[kMaxStateDim] = {};
  float input_scale[kMaxStateDim] = {};
  float amplitude[kMaxActionDim] = {};
  // Linear W (U x D) or RBF beta (U x N).
  float weights[kMaxActionDim * (kMaxBasis > kMaxStateDim ? kMaxBasis : kMaxStateDim)] = {};
  float bias[kMaxActionDim] = {};                         // linear only
  float centres[kMaxBasis * kMaxStateDim] = {};           // RBF only
  float lengthscales[kMaxActionDim * kMaxStateDim] = {};  // RBF only
};

// A linear policy when basis_count is 0, an RBF policy of basis_count functions otherwise.
inline PolicyDescription describe_policy(const PolicyArrays& a, std::uint8_t state_dim, std::uint8_t action_dim,
                                         std::uint16_t basis_count) {
  PolicyDescription p;
  p.kind = basis_count == 0 ? blob::PolicyKind::kLinear : blob::PolicyKind::kRbf;
  p.state_dim = state_dim;
  p.action_dim = action_dim;
  p.basis_count = basis_count;
  p.input_mean = a.input_mean;
  p.input_scale = a.input_scale;
  p.amplitude = a.amplitude;
  if (basis_count == 0) {
    p.linear_weights = a.weights;
    p.linear_bias = a.bias;
  } else {
    p.rbf_centres = a.centres;
    p.rbf_lengthscales = a.lengthscales;
    p.rbf_weights = a.weights;
  }
  return p;
}

struct ModelArrays {
  float input_mean[kMaxGateInputs] = {};
  float input_scale[kMaxGateInputs] = {};
  float target_mean[kMaxStateDim] = {};
  float target_scale[kMaxStateDim] = {};
  float inducing[kMaxGatePoints * kMaxGateInputs] = {};
  float lengthscales[kMaxStateDim * kMaxGateInputs] = {};
  float signal_variance[kMaxStateDim] = {};
  float noise_variance[kMaxStateDim] = {};
  float beta[kMaxStateDim * kMaxGatePoints] = {};
  float variance_factor[kMaxStateDim * blob::model_packed_size(kMaxGatePoints)] = {};
};

// point_count 0 describes no model (a v1.0 blob).
inline ModelDescription describe_model(const ModelArrays& a, std::uint16_t point_count) {
  ModelDescription m;
  if (point_count == 0) return m;
  m.point_count = point_count;
  m.input_mean = a.input_mean;
  m.input_scale = a.input_scale;
  m.target_mean = a.target_mean;
  m.target_scale = a.target_scale;
  m.inducing = a.inducing;
  m.lengthscales = a.lengthscales;
  m.signal_variance = a.signal_variance;
  m.noise_variance = a.noise_variance;
  m.beta = a.beta;
  m.variance_factor = a.variance_factor;
  return m;
}

}  // namespace safepilco

#endif  // SAFEPILCO_BLOB_ARRAYS_H_
