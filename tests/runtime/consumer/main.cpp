// Encodes a blob, installs it in a Controller and runs a step: exit 0 when all of that works.
#include <cstdio>

#include "safepilco/blob_encoder.h"
#include "safepilco/controller.h"

// The capacity chosen when the runtime was built reaches the consumer through the package.
static_assert(safepilco::kMaxBasis == EXPECTED_MAX_BASIS, "capacity definitions did not propagate");

int main() {
  const float mean[2] = {0.0f, 0.0f}, scale[2] = {1.0f, 1.0f}, amplitude[1] = {1.0f};
  const float weights[2] = {1.0f, 0.0f}, bias[1] = {0.0f};
  safepilco::BlobContents contents;
  contents.policy.state_dim = 2;
  contents.policy.action_dim = 1;
  contents.policy.input_mean = mean;
  contents.policy.input_scale = scale;
  contents.policy.amplitude = amplitude;
  contents.policy.linear_weights = weights;
  contents.policy.linear_bias = bias;
  contents.metadata.task_name = "consumer";
  static std::uint8_t blob[512];
  const safepilco::EncodeResult encoded = safepilco::encode_blob(contents, blob, sizeof blob);
  safepilco::ControllerConfig config;
  config.state_dim = 2;
  config.action_dim = 1;
  config.action_lo[0] = -1.0f;
  config.action_hi[0] = 1.0f;
  static safepilco::Controller controller(config);
  const safepilco::LoadResult loaded = controller.load(blob, encoded.size);
  const float x[2] = {0.5f, 0.0f};
  float u = 0.0f;
  const safepilco::StepStatus status = controller.step(x, &u);
  std::printf("encode %s, load %s, policy %d, u = %.6f\n", safepilco::to_string(encoded.error),
              safepilco::to_string(loaded.error), status.used_policy() ? 1 : 0, static_cast<double>(u));
  return encoded.ok() && loaded.ok() && status.used_policy() && u > 0.47f && u < 0.48f ? 0 : 1;
}
