// Size probe: the runtime as a firmware uses it (controller = loader + policies + safety gate)
// and nothing else, no printf. Built twice, with and without the runtime
// (SAFEPILCO_SIZE_PROBE_BASELINE); the difference of the two images is the runtime's flash and
// static RAM at the default capacity (measure by difference, as TFLM does). Inputs come through
// volatile or external objects so that nothing is optimised away.
#include <cstddef>
#include <cstdint>

#include "safepilco/config.h"

#if !defined(SAFEPILCO_SIZE_PROBE_BASELINE)
#include "safepilco/controller.h"
#endif

// The blob "received" at run time (the probe is only measured, never run). Mutable and with
// external linkage, so the compiler cannot know its content.
extern std::uint8_t g_probe_blob[64];
std::uint8_t g_probe_blob[64];
volatile std::size_t g_probe_blob_size = sizeof g_probe_blob;

namespace {
volatile float g_state[safepilco::kMaxStateDim];
volatile float g_action[safepilco::kMaxActionDim];
volatile int g_sink;
}  // namespace

#if !defined(SAFEPILCO_SIZE_PROBE_BASELINE)
namespace {
safepilco::ControllerConfig make_config() {
  safepilco::ControllerConfig config;
  config.state_dim = 4;
  config.action_dim = 1;
  config.action_lo[0] = -1.0f;
  config.action_hi[0] = 1.0f;
  return config;
}
safepilco::Controller g_controller(make_config());
}  // namespace
#endif

int main() {
  float state[safepilco::kMaxStateDim];
  float action[safepilco::kMaxActionDim] = {};
  for (std::size_t d = 0; d < safepilco::kMaxStateDim; ++d) state[d] = g_state[d];
#if !defined(SAFEPILCO_SIZE_PROBE_BASELINE)
  const safepilco::LoadResult loaded = g_controller.load(g_probe_blob, g_probe_blob_size);
  const safepilco::StepStatus status = g_controller.step(state, action);
  g_sink = static_cast<int>(loaded.error) + static_cast<int>(status.fallback);
#else
  g_sink = static_cast<int>(state[0]) + g_probe_blob[0] + static_cast<int>(g_probe_blob_size);
#endif
  for (std::size_t a = 0; a < safepilco::kMaxActionDim; ++a) g_action[a] = action[a];
  return 0;
}
