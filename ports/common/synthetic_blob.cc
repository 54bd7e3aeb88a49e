#include "synthetic_blob.h"

#include "safepilco/blob_encoder.h"
#include "safepilco/config.h"

namespace safepilco {
namespace {

constexpr std::size_t kMaxFloats = kMaxBasis * kMaxStateDim;

struct Parameters {
  float mean[kMaxStateDim];
  float scale[kMaxStateDim];
  float amplitude[kMaxActionDim];
  float weights[kMaxFloats];
  float bias[kMaxActionDim];
  float centres[kMaxFloats];
  float lengthscales[kMaxActionDim * kMaxStateDim];
};
Parameters g_parameters;  // static: too large for a small stack

void copy_or_fill(Lcg& random, const float* given, float* out, std::size_t count, float lo, float hi) {
  for (std::size_t i = 0; i < count; ++i) out[i] = given != nullptr ? given[i] : random.next(lo, hi);
}

}  // namespace

std::size_t make_synthetic_blob(const SyntheticPolicy& spec, std::uint8_t* out, std::size_t capacity) {
  const std::size_t d = spec.state_dim;
  const std::size_t u = spec.action_dim;
  const std::size_t n = spec.basis;
  if (d > kMaxStateDim || u > kMaxActionDim || n > kMaxBasis) return 0;
  Lcg random{spec.seed};
  Parameters& p = g_parameters;
  copy_or_fill(random, spec.input_mean, p.mean, d, -0.1f, 0.1f);
  copy_or_fill(random, spec.input_scale, p.scale, d, 0.5f, 2.0f);
  random.fill(p.amplitude, u, 1.0f, 2.0f);
  if (spec.amplitude > 0.0f) {
    for (std::size_t a = 0; a < u; ++a) p.amplitude[a] = spec.amplitude;
  }
  random.fill(p.bias, u, -0.5f, 0.5f);
  random.fill(p.weights, n == 0 ? u * d : u * n, -1.0f, 1.0f);
  random.fill(p.centres, n * d, -1.0f, 1.0f);
  random.fill(p.lengthscales, u * d, 0.5f, 2.0f);

  BlobContents contents;
  PolicyDescription& policy = contents.policy;
  policy.kind = n == 0 ? blob::PolicyKind::kLinear : blob::PolicyKind::kRbf;
  policy.state_dim = spec.state_dim;
  policy.action_dim = spec.action_dim;
  policy.basis_count = spec.basis;
  policy.input_mean = p.mean;
  policy.input_scale = p.scale;
  policy.amplitude = p.amplitude;
  if (n == 0) {
    policy.linear_weights = p.weights;
    policy.linear_bias = p.bias;
  } else {
    policy.rbf_centres = p.centres;
    policy.rbf_lengthscales = p.lengthscales;
    policy.rbf_weights = p.weights;
  }
  contents.gate.safe_set = spec.safe_set;
  contents.metadata.task_name = spec.task;
  contents.metadata.trainer_version = "synthetic";
  contents.metadata.seed = spec.seed;
  const EncodeResult encoded = encode_blob(contents, out, capacity);
  return encoded.ok() ? encoded.size : 0;
}

}  // namespace safepilco
