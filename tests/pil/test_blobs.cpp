#include "test_blobs.h"

#include <stdexcept>
#include <string>

#include "safepilco/blob_encoder.h"

namespace pil_test {
namespace {

struct Lcg {
  std::uint32_t state;
  float next(float lo, float hi) {
    state = state * 1664525u + 1013904223u;
    return lo + (hi - lo) * static_cast<float>(state >> 8) / 16777216.0f;
  }
  std::vector<float> values(std::size_t count, float lo, float hi) {
    std::vector<float> out(count);
    for (float& v : out) v = next(lo, hi);
    return out;
  }
};

std::vector<float> or_fill(const std::vector<float>& given, std::size_t count, float value) {
  return given.empty() ? std::vector<float>(count, value) : given;
}

}  // namespace

std::vector<std::uint8_t> make_blob(const PolicySpec& spec) {
  Lcg random{spec.seed};
  const std::size_t d = spec.state_dim;
  const std::size_t u = spec.action_dim;
  const std::size_t n = spec.basis;
  const std::vector<float> mean = or_fill(spec.input_mean, d, 0.0f);
  const std::vector<float> scale = or_fill(spec.input_scale, d, 1.0f);
  const std::vector<float> amplitude(u, spec.amplitude);
  const std::vector<float> weights = random.values(n == 0 ? u * d : u * n, -1.5f, 1.5f);
  const std::vector<float> bias = random.values(u, -0.3f, 0.3f);
  const std::vector<float> centres = random.values(n * d, -1.0f, 1.0f);
  const std::vector<float> lengthscales = random.values(u * d, 0.5f, 1.5f);

  safepilco::BlobContents contents;
  safepilco::PolicyDescription& policy = contents.policy;
  policy.kind = n == 0 ? safepilco::blob::PolicyKind::kLinear : safepilco::blob::PolicyKind::kRbf;
  policy.state_dim = spec.state_dim;
  policy.action_dim = spec.action_dim;
  policy.basis_count = spec.basis;
  policy.input_mean = mean.data();
  policy.input_scale = scale.data();
  policy.amplitude = amplitude.data();
  if (n == 0) {
    policy.linear_weights = weights.data();
    policy.linear_bias = bias.data();
  } else {
    policy.rbf_centres = centres.data();
    policy.rbf_lengthscales = lengthscales.data();
    policy.rbf_weights = weights.data();
  }
  contents.gate.safe_set = spec.safe_set;
  contents.metadata.task_name = "pil-test";
  contents.metadata.trainer_version = "test";
  contents.metadata.seed = spec.seed;

  std::vector<std::uint8_t> blob(safepilco::encoded_blob_size(contents));
  const safepilco::EncodeResult encoded = safepilco::encode_blob(contents, blob.data(), blob.size());
  if (!encoded.ok()) {
    throw std::runtime_error(std::string("test blob refused by the encoder: ") + safepilco::to_string(encoded.error));
  }
  blob.resize(encoded.size);
  return blob;
}

safepilco::pil::PlantConfig plant_config(std::uint8_t state_dim, std::uint8_t action_dim, float bound) {
  safepilco::pil::PlantConfig plant;
  plant.state_dim = state_dim;
  plant.action_dim = action_dim;
  for (std::size_t a = 0; a < action_dim; ++a) {
    plant.action_lo[a] = -bound;
    plant.action_hi[a] = bound;
  }
  return plant;
}

}  // namespace pil_test
