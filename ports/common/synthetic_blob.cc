#include "synthetic_blob.h"

#include "safepilco/blob_arrays.h"
#include "safepilco/blob_encoder.h"
#include "safepilco/config.h"

namespace safepilco {
namespace {

// Static: too large for a small stack.
PolicyArrays g_policy;
ModelArrays g_model;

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
  PolicyArrays& p = g_policy;
  copy_or_fill(random, spec.input_mean, p.input_mean, d, -0.1f, 0.1f);
  copy_or_fill(random, spec.input_scale, p.input_scale, d, 0.5f, 2.0f);
  random.fill(p.amplitude, u, 1.0f, 2.0f);
  if (spec.amplitude > 0.0f) {
    for (std::size_t a = 0; a < u; ++a) p.amplitude[a] = spec.amplitude;
  }
  random.fill(p.bias, u, -0.5f, 0.5f);
  random.fill(p.weights, n == 0 ? u * d : u * n, -1.0f, 1.0f);
  random.fill(p.centres, n * d, -1.0f, 1.0f);
  random.fill(p.lengthscales, u * d, 0.5f, 2.0f);

  BlobContents contents;
  contents.policy = describe_policy(p, spec.state_dim, spec.action_dim, spec.basis);
  contents.gate.safe_set = spec.safe_set;
  const std::size_t m = spec.model_points, f = d + u, packed = blob::model_packed_size(m);
  if (m > kMaxGatePoints) return 0;
  if (m > 0) {
    ModelArrays& g = g_model;
    random.fill(g.input_mean, f, -0.1f, 0.1f);
    random.fill(g.input_scale, f, 0.5f, 2.0f);
    random.fill(g.target_mean, d, -0.001f, 0.001f);
    random.fill(g.target_scale, d, 0.005f, 0.02f);
    random.fill(g.inducing, m * f, -1.5f, 1.5f);
    random.fill(g.lengthscales, d * f, 0.5f, 3.0f);
    for (std::size_t a = 0; a < d; ++a) g.signal_variance[a] = 1.0f;
    random.fill(g.noise_variance, d, 1e-4f, 1e-2f);
    random.fill(g.beta, d * m, -1.0f, 1.0f);
    for (std::size_t a = 0; a < d; ++a) {
      for (std::size_t j = 0, k = 0; j < m; ++j) {  // a factor packed by columns, the diagonal first
        for (std::size_t i = j; i < m; ++i, ++k)
          g.variance_factor[a * packed + k] = i == j ? 0.5f : random.next(-0.01f, 0.01f);
      }
    }
    contents.model = describe_model(g, spec.model_points);
  }
  contents.metadata.task_name = spec.task;
  contents.metadata.trainer_version = "synthetic";
  contents.metadata.seed = spec.seed;
  const EncodeResult encoded = encode_blob(contents, out, capacity);
  return encoded.ok() ? encoded.size : 0;
}

}  // namespace safepilco
