// Instructions per control step (safety gate + policy) for every size of issue 2's table, on
// the emulated board under -icount shift=0. Prints one line per size:
//   BENCH {"task": "...", "state": D, "action": U, "basis": N, "instructions": I, "policy_instructions": P}
// ports/bench/embedded_report.py turns these into build/<preset>/bench/embedded.json.
//
// Each figure is the mean over kRepetitions calls, minus the same loop around an empty call, so
// it is the cost of the step itself; the compiler barriers keep the work between the counter
// reads (docs/embedded.md 2.2).
#include <cstdio>
#include <new>

#include "bench_sizes.h"
#include "safepilco/blob_encoder.h"
#include "safepilco/blob_loader.h"
#include "safepilco/board.h"
#include "safepilco/controller.h"

namespace {

using safepilco::bench::BenchSize;
namespace board = safepilco::board;
namespace blob = safepilco::blob;

constexpr int kRepetitions = 100;
constexpr std::size_t kMaxFloats = 1024;
constexpr std::size_t kBlobCapacity = 4096;

// Deterministic parameters in [lo, hi] (a 32-bit LCG: same numbers on every board).
struct Parameters {
  std::uint32_t seed = 12345u;
  float next(float lo, float hi) {
    seed = seed * 1664525u + 1013904223u;
    return lo + (hi - lo) * static_cast<float>(seed >> 8) * (1.0f / 16777216.0f);
  }
  void fill(float* values, std::size_t count, float lo, float hi) {
    for (std::size_t i = 0; i < count; ++i) values[i] = next(lo, hi);
  }
};

struct BenchPolicy {
  float mean[safepilco::kMaxStateDim];
  float scale[safepilco::kMaxStateDim];
  float amplitude[safepilco::kMaxActionDim];
  float weights[kMaxFloats];
  float bias[safepilco::kMaxActionDim];
  float centres[kMaxFloats];
  float lengthscales[kMaxFloats];
};

BenchPolicy g_policy;
std::uint8_t g_blob[kBlobCapacity];
safepilco::LoadedBlob g_loaded;

std::size_t make_blob(const BenchSize& size) {
  Parameters random;
  const std::size_t d = size.state_dim;
  const std::size_t u = size.action_dim;
  const std::size_t n = size.basis;
  random.fill(g_policy.mean, d, -0.1f, 0.1f);
  random.fill(g_policy.scale, d, 0.5f, 2.0f);
  random.fill(g_policy.amplitude, u, 1.0f, 2.0f);
  random.fill(g_policy.bias, u, -0.5f, 0.5f);
  random.fill(g_policy.weights, n == 0 ? u * d : u * n, -1.0f, 1.0f);
  random.fill(g_policy.centres, n * d, -1.0f, 1.0f);
  random.fill(g_policy.lengthscales, u * d, 0.5f, 2.0f);

  safepilco::BlobContents contents;
  safepilco::PolicyDescription& policy = contents.policy;
  policy.kind = n == 0 ? blob::PolicyKind::kLinear : blob::PolicyKind::kRbf;
  policy.state_dim = size.state_dim;
  policy.action_dim = size.action_dim;
  policy.basis_count = size.basis;
  policy.input_mean = g_policy.mean;
  policy.input_scale = g_policy.scale;
  policy.amplitude = g_policy.amplitude;
  if (n == 0) {
    policy.linear_weights = g_policy.weights;
    policy.linear_bias = g_policy.bias;
  } else {
    policy.rbf_centres = g_policy.centres;
    policy.rbf_lengthscales = g_policy.lengthscales;
    policy.rbf_weights = g_policy.weights;
  }
  contents.gate.safe_set = size.safe_set;
  contents.metadata.task_name = size.task;
  contents.metadata.trainer_version = "bench";
  const safepilco::EncodeResult encoded = safepilco::encode_blob(contents, g_blob, sizeof g_blob);
  return encoded.ok() ? encoded.size : 0;
}

safepilco::ControllerConfig config_for(const BenchSize& size) {
  safepilco::ControllerConfig config;
  config.state_dim = size.state_dim;
  config.action_dim = size.action_dim;
  for (std::size_t a = 0; a < size.action_dim; ++a) {
    config.action_lo[a] = -2.0f;
    config.action_hi[a] = 2.0f;
  }
  return config;
}

__attribute__((noinline)) void empty_step(const float* state, float* action) {
  __asm volatile("" : : "r"(state), "r"(action) : "memory");
}

template <typename Step>
std::uint32_t mean_instructions(Step&& step) {
  const std::uint64_t begin = board::counter_read();
  for (int k = 0; k < kRepetitions; ++k) {
    __asm volatile("" ::: "memory");
    step();
    __asm volatile("" ::: "memory");
  }
  const std::uint64_t elapsed = board::counter_read() - begin;
  return static_cast<std::uint32_t>((elapsed + kRepetitions / 2) / kRepetitions);
}

bool bench(const BenchSize& size) {
  const std::size_t blob_size = make_blob(size);
  if (blob_size == 0) {
    std::printf("bench %s: the encoder refused the blob\n", size.task);
    return false;
  }
  // The controller is large (two A/B slots at full capacity): static, as in a firmware.
  static safepilco::Controller* controller = nullptr;
  alignas(safepilco::Controller) static unsigned char storage[sizeof(safepilco::Controller)];
  if (controller != nullptr) controller->~Controller();
  controller = new (storage) safepilco::Controller(config_for(size));
  const safepilco::LoadResult loaded = controller->load(g_blob, blob_size);
  const safepilco::LoadResult parsed = safepilco::load_blob(g_blob, blob_size, &g_loaded);
  if (!loaded.ok() || !parsed.ok()) {
    std::printf("bench %s: blob refused: %s\n", size.task, safepilco::to_string(loaded.error));
    return false;
  }

  float state[safepilco::kMaxStateDim];
  float action[safepilco::kMaxActionDim];
  Parameters random;
  random.seed = 777u;
  random.fill(state, size.state_dim, -0.5f, 0.5f);
  state[0] = 0.5f;  // SafeCars' clause: x1 far from 0
  const safepilco::StepStatus status = controller->step(state, action);
  if (!status.used_policy()) {
    std::printf("bench %s: the gate ran the fallback (reason %d)\n", size.task, static_cast<int>(status.fallback));
    return false;
  }

  const std::uint32_t overhead = mean_instructions([&] { empty_step(state, action); });
  const std::uint32_t step = mean_instructions([&] { controller->step(state, action); });
  const std::uint32_t policy = mean_instructions([&] { g_loaded.policy.evaluate(state, action); });
  std::printf(
      "BENCH {\"task\": \"%s\", \"state\": %u, \"action\": %u, \"basis\": %u, \"instructions\": %lu, "
      "\"policy_instructions\": %lu}\n",
      size.task, static_cast<unsigned>(size.state_dim), static_cast<unsigned>(size.action_dim),
      static_cast<unsigned>(size.basis), static_cast<unsigned long>(step - overhead),
      static_cast<unsigned long>(policy - overhead));
  return true;
}

}  // namespace

int main() {
  board::counter_start();
  int failures = 0;
  for (const BenchSize& size : safepilco::bench::kBenchSizes) failures += bench(size) ? 0 : 1;
  std::printf("BENCH-DONE board=%s failures=%d\n", board::name(), failures);
  return failures;
}
