#include "bench_blob.h"

#include "safepilco/blob_encoder.h"
#include "safepilco/config.h"

namespace safepilco::bench {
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

}  // namespace

std::size_t make_bench_blob(const BenchSize& size, std::uint8_t* out, std::size_t capacity) {
  Lcg random;
  Parameters& p = g_parameters;
  const std::size_t d = size.state_dim;
  const std::size_t u = size.action_dim;
  const std::size_t n = size.basis;
  random.fill(p.mean, d, -0.1f, 0.1f);
  random.fill(p.scale, d, 0.5f, 2.0f);
  random.fill(p.amplitude, u, 1.0f, 2.0f);
  random.fill(p.bias, u, -0.5f, 0.5f);
  random.fill(p.weights, n == 0 ? u * d : u * n, -1.0f, 1.0f);
  random.fill(p.centres, n * d, -1.0f, 1.0f);
  random.fill(p.lengthscales, u * d, 0.5f, 2.0f);

  BlobContents contents;
  PolicyDescription& policy = contents.policy;
  policy.kind = n == 0 ? blob::PolicyKind::kLinear : blob::PolicyKind::kRbf;
  policy.state_dim = size.state_dim;
  policy.action_dim = size.action_dim;
  policy.basis_count = size.basis;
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
  contents.gate.safe_set = size.safe_set;
  contents.metadata.task_name = size.task;
  contents.metadata.trainer_version = "bench";
  const EncodeResult encoded = encode_blob(contents, out, capacity);
  return encoded.ok() ? encoded.size : 0;
}

}  // namespace safepilco::bench
