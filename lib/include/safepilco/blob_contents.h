// A plain, heap-free description of everything a blob carries. The host exporter fills one from a
// trained policy and hands it to encode_blob(); the arrays stay owned by the caller.
// All arrays are row-major float32; D = state_dim, U = action_dim, N = basis_count.
#ifndef SAFEPILCO_BLOB_CONTENTS_H_
#define SAFEPILCO_BLOB_CONTENTS_H_

#include <cstdint>

#include "safepilco/blob_layout.h"
#include "safepilco/safe_set.h"

namespace safepilco {

struct PolicyDescription {
  blob::PolicyKind kind = blob::PolicyKind::kLinear;
  std::uint8_t state_dim = 0;          // D
  std::uint8_t action_dim = 0;         // U
  std::uint16_t basis_count = 0;       // N (rbf), 0 for linear
  const float* input_mean = nullptr;   // [D]   mu
  const float* input_scale = nullptr;  // [D]   sigma > 0; x~ = (x - mu) / sigma
  const float* amplitude = nullptr;    // [U]   e > 0 (max_action): u = e .* sin(.)
  // Linear policy: u = e .* sin(W x~ + b)
  const float* linear_weights = nullptr;  // [U*D] W
  const float* linear_bias = nullptr;     // [U]   b
  // RBF policy: u_a = e_a sin(sum_i beta_ai exp(-1/2 sum_d ((x~_d - c_id) / l_ad)^2))
  const float* rbf_centres = nullptr;       // [N*D] c_i, shared by all outputs
  const float* rbf_lengthscales = nullptr;  // [U*D] l_a > 0 (not squared, not log)
  const float* rbf_weights = nullptr;       // [U*N] beta_a = (K_a + 1e-4 I)^-1 y_a
};

struct GateDescription {
  blob::FallbackKind fallback_kind = blob::FallbackKind::kFirmware;
  const float* fallback_action = nullptr;  // [U], required for kConstant
  const float* action_lo = nullptr;        // [U] optional (both or neither): tighter than hardware
  const float* action_hi = nullptr;        // [U]
  const float* slew_limit = nullptr;       // [U] optional: max |u_t - u_{t-1}| per step
  SafeSet safe_set;                        // raw (un-normalised) state coordinates
};

// The predictive gate's dynamics model (blob v2 model section; blob_layout.h gives the
// formulas). F = D + U inputs, E = D outputs, M = point_count inducing inputs. A null
// description (point_count 0) writes a v1.0 blob without the section.
struct ModelDescription {
  std::uint16_t point_count = 0;           // M, 1 .. kMaxGatePoints; 0: no model
  const float* input_mean = nullptr;       // [F]
  const float* input_scale = nullptr;      // [F] > 0
  const float* target_mean = nullptr;      // [E]
  const float* target_scale = nullptr;     // [E] > 0
  const float* inducing = nullptr;         // [M*F] normalised inputs
  const float* lengthscales = nullptr;     // [E*F] > 0, normalised input units
  const float* signal_variance = nullptr;  // [E] > 0
  const float* noise_variance = nullptr;   // [E] > 0
  const float* beta = nullptr;             // [E*M]
  const float* variance_factor = nullptr;  // [E * M(M+1)/2] lower Cholesky factors of iK_a, by columns
};

struct MetadataDescription {
  const char* task_name = "";        // at most 31 printable ASCII characters
  const char* trainer_version = "";  // at most 15 printable ASCII characters
  std::uint64_t seed = 0;
  float predicted_risk = 0.0f;  // in [0, 1], at export
  float risk_threshold = 0.0f;  // in [0, 1]
  bool export_forced = false;   // must be true when predicted_risk > risk_threshold
};

struct BlobContents {
  PolicyDescription policy;
  GateDescription gate;
  ModelDescription model;
  MetadataDescription metadata;
};

}  // namespace safepilco

#endif  // SAFEPILCO_BLOB_CONTENTS_H_
