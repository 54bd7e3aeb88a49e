// Encodes blobs, installs them in a Controller and runs steps: exit 0 when all of that works.
// The second blob is linear with every state coordinate the capacity allows, so that with a
// capacity above 16 the linear kernel's leading loop runs too (package_test.cmake builds one).
#include <cmath>
#include <cstdio>
#include <new>

#include "safepilco/blob_encoder.h"
#include "safepilco/controller.h"

// The capacity chosen when the runtime was built reaches the consumer through the package.
static_assert(safepilco::kMaxBasis == EXPECTED_MAX_BASIS, "capacity definitions did not propagate");
static_assert(safepilco::kMaxStateDim == EXPECTED_MAX_STATE_DIM, "capacity definitions did not propagate");

namespace {

constexpr std::size_t kD = safepilco::kMaxStateDim;
std::uint8_t blob[4096];

// u = sin(b + sum_d w_d (x_d - mu_d)) with sigma = 1 and e = 1, through Controller::step; true
// when the step ran the policy and agrees with the same sum in double precision.
bool linear_step(std::size_t D, const float* mean, const float* weights, const float* x) {
  float scale[kD], amplitude[1] = {1.0f}, bias[1] = {0.25f};
  for (std::size_t d = 0; d < D; ++d) scale[d] = 1.0f;
  safepilco::BlobContents contents;
  contents.policy.state_dim = static_cast<std::uint8_t>(D);
  contents.policy.action_dim = 1;
  contents.policy.input_mean = mean;
  contents.policy.input_scale = scale;
  contents.policy.amplitude = amplitude;
  contents.policy.linear_weights = weights;
  contents.policy.linear_bias = bias;
  contents.metadata.task_name = "consumer";
  const safepilco::EncodeResult encoded = safepilco::encode_blob(contents, blob, sizeof blob);
  safepilco::ControllerConfig config;
  config.state_dim = static_cast<std::uint8_t>(D);
  config.action_dim = 1;
  config.action_lo[0] = -1.0f;
  config.action_hi[0] = 1.0f;
  static safepilco::Controller controller(config);
  controller.~Controller();
  new (&controller) safepilco::Controller(config);
  const safepilco::LoadResult loaded = controller.load(blob, encoded.size);
  float u = 0.0f;
  const safepilco::StepStatus status = controller.step(x, &u);
  double pre = bias[0];
  for (std::size_t d = 0; d < D; ++d) pre += double{weights[d]} * (double{x[d]} - double{mean[d]});
  const double expected = std::sin(pre);
  std::printf("D = %u: encode %s, load %s, policy %d, u = %.6f (double: %.6f)\n", static_cast<unsigned>(D),
              safepilco::to_string(encoded.error), safepilco::to_string(loaded.error), status.used_policy() ? 1 : 0,
              static_cast<double>(u), expected);
  return encoded.ok() && loaded.ok() && status.used_policy() && std::fabs(u - expected) < 1e-5;
}

}  // namespace

int main() {
  const float mean2[2] = {0.0f, 0.0f}, weights2[2] = {1.0f, 0.0f}, x2[2] = {0.5f, 0.0f};
  float mean[kD], weights[kD], x[kD];
  for (std::size_t d = 0; d < kD; ++d) {  // every term distinct, so a dropped or repeated one shows
    mean[d] = 20.0f + 0.1f * static_cast<float>(d);
    weights[d] = 0.05f * static_cast<float>(d + 1);
    x[d] = mean[d] + (d % 2 == 0 ? 0.125f : -0.0625f);
  }
  const bool small = linear_step(2, mean2, weights2, x2);
  const bool full = linear_step(kD, mean, weights, x);
  return small && full ? 0 : 1;
}
