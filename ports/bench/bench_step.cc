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
#include "safepilco/blob_loader.h"
#include "safepilco/board.h"
#include "safepilco/controller.h"
#include "safepilco/predictive_gate.h"

namespace {

using safepilco::bench::BenchSize;
namespace board = safepilco::board;

constexpr int kRepetitions = 100;
constexpr std::size_t kBlobCapacity = 16384;  // SafeCars with a 40-point gate model: 15.9 KB

std::uint8_t g_blob[kBlobCapacity];
safepilco::LoadedBlob g_loaded;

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
  const std::size_t blob_size = safepilco::make_synthetic_blob(size, g_blob, sizeof g_blob);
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
  safepilco::Lcg random{777u};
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

// The predictive gate (docs/runtime.md): SafeCars' policy (RBF 40, D = 4, U = 1, its clause)
// with an M-point model, the gate in fallback mode; the state and its prediction are safe, so
// every step evaluates the policy and judges its action. Prints
//   BENCH-GATE {"task": "SafeCars", "points": M, "instructions": I, "gate_instructions": G,
//               "blob_bytes": B, "model_bytes": S}
// I: the whole step (gate + policy + prediction + risk), G: I minus the same step without the gate.
safepilco::GateModel g_gate_models[2];  // the firmware's model storage (one per A/B slot)

bool bench_predictive(const BenchSize& size, std::uint16_t points) {
  safepilco::SyntheticPolicy spec = size;
  spec.model_points = points;
  const std::size_t blob_size = safepilco::make_synthetic_blob(spec, g_blob, sizeof g_blob);
  safepilco::ControllerConfig config = config_for(size);
  config.predictive = safepilco::PredictiveGate::kFallback;
  config.gate_models = g_gate_models;
  config.predictive_step = safepilco::predictive_gate_step;
  static safepilco::Controller* controller = nullptr;
  alignas(safepilco::Controller) static unsigned char storage[sizeof(safepilco::Controller)];
  if (controller != nullptr) controller->~Controller();
  controller = new (storage) safepilco::Controller(config);
  if (blob_size == 0 || !controller->load(g_blob, blob_size).ok()) {
    std::printf("bench gate M=%u: blob refused\n", static_cast<unsigned>(points));
    return false;
  }
  float state[safepilco::kMaxStateDim];
  float action[safepilco::kMaxActionDim];
  safepilco::Lcg random{777u};
  random.fill(state, size.state_dim, -0.5f, 0.5f);
  state[0] = 0.5f;
  const safepilco::StepStatus status = controller->step(state, action);
  if (!status.used_policy() || controller->counters().predictive_checks != 1) {
    std::printf("bench gate M=%u: the gate did not run the policy (reason %d)\n", static_cast<unsigned>(points),
                static_cast<int>(status.fallback));
    return false;
  }
  const std::uint32_t overhead = mean_instructions([&] { empty_step(state, action); });
  const std::uint32_t step = mean_instructions([&] { controller->step(state, action); });
  // The same blob without the gate: the plain step of this policy.
  safepilco::ControllerConfig plain = config_for(size);
  controller->~Controller();
  controller = new (storage) safepilco::Controller(plain);
  controller->load(g_blob, blob_size);
  const std::uint32_t ungated = mean_instructions([&] { controller->step(state, action); });
  const std::size_t model_bytes =
      safepilco::blob::model_section_size(std::size_t{size.state_dim} + size.action_dim, size.state_dim, points);
  std::printf(
      "BENCH-GATE {\"task\": \"%s\", \"points\": %u, \"instructions\": %lu, \"gate_instructions\": %lu, "
      "\"blob_bytes\": %u, \"model_bytes\": %u, \"gate_model_ram\": %u}\n",
      size.task, static_cast<unsigned>(points), static_cast<unsigned long>(step - overhead),
      static_cast<unsigned long>(step - ungated), static_cast<unsigned>(blob_size), static_cast<unsigned>(model_bytes),
      static_cast<unsigned>(sizeof(safepilco::GateModel)));
  return true;
}

}  // namespace

int main() {
  board::counter_start();
  int failures = 0;
  for (const BenchSize& size : safepilco::bench::kBenchSizes) failures += bench(size) ? 0 : 1;
  for (std::uint16_t points : {10, 20, 40}) {
    if (points <= safepilco::kMaxGatePoints)
      failures += bench_predictive(safepilco::bench::kBenchSizes[5], points) ? 0 : 1;
  }
  std::printf("BENCH-DONE board=%s failures=%d\n", board::name(), failures);
  return failures;
}
