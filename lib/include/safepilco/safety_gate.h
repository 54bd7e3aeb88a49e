// The online safety gate: decides, every control step, whether the learned policy's action may
// be applied, and bounds whatever is applied. Simplex-style: its parameters are validated
// independently of the policy, and its fallback is the firmware's own controller.
#ifndef SAFEPILCO_SAFETY_GATE_H_
#define SAFEPILCO_SAFETY_GATE_H_

#include <cstddef>
#include <cstdint>

#include "safepilco/config.h"
#include "safepilco/safe_set.h"

namespace safepilco {

// Why the fallback ran instead of the policy (kNone: the policy ran).
enum class FallbackReason : std::uint8_t {
  kNone = 0,
  kNoPolicy,         // no valid blob installed
  kNonFiniteState,   // NaN or Inf in the state
  kOutsideSafeSet,   // the state left the safe set this step (latches)
  kLatched,          // the safe set was left earlier and the latch was not reset
  kNonFiniteAction,  // the policy produced NaN or Inf
  kPredictedUnsafe,  // predictive gate: the action's predicted next state leaves the safe set with
                     // probability above epsilon (and shrinking, if enabled, found no acceptable one)
};

// Adjustments applied to the executed action (bit mask).
enum Adjustment : std::uint8_t {
  kAdjustNone = 0,
  kAdjustClamped = 0x01,      // clamped to the action bounds
  kAdjustSlewLimited = 0x02,  // limited to the slew rate
  kAdjustShrunk = 0x04,       // predictive gate: moved toward the fallback's action until acceptable
};

struct alignas(4) StepStatus {  // alignas: one register, returned without byte shuffling
  FallbackReason fallback = FallbackReason::kNone;
  std::uint8_t adjustments = kAdjustNone;  // Adjustment bits
  bool latched = false;                    // the outside-safe-set latch is set (after this step)

  constexpr bool used_policy() const { return fallback == FallbackReason::kNone; }
};

struct GateCounters {
  std::uint32_t steps = 0;
  std::uint32_t no_policy = 0;
  std::uint32_t non_finite_state = 0;
  std::uint32_t outside_safe_set = 0;
  std::uint32_t latched = 0;
  std::uint32_t non_finite_action = 0;
  std::uint32_t clamped = 0;
  std::uint32_t slew_limited = 0;
  std::uint32_t blobs_accepted = 0;
  std::uint32_t blobs_rejected = 0;
  // Predictive gate (blob v2 with a model, ControllerConfig::predictive != kOff):
  std::uint32_t predictive_checks = 0;  // steps whose policy action was judged by the model
  std::uint32_t predicted_unsafe = 0;   // of those, the fallback ran (kPredictedUnsafe)
  std::uint32_t shrunk = 0;             // of those, a shrunk action was applied (kAdjustShrunk)
};

// True when every state[0 .. n) is finite. Branch-free: x * 0 is 0 for finite x, NaN otherwise.
inline bool all_finite(const float* values, std::size_t n) {
  float acc = 0.0f;
  for (std::size_t i = 0; i < n; ++i) acc += values[i] * 0.0f;
  return acc == 0.0f;
}

// The state is inside the conjunction of clauses[0 .. count) when every clause has a literal
// that holds; no clauses is everything. A literal whose dim is not below state_dim never holds.
bool clauses_hold(const Clause* clauses, std::size_t count, const float* state, std::size_t state_dim);

inline bool safe_set_contains(const SafeSet& set, const float* state, std::size_t state_dim) {
  return clauses_hold(set.clauses, set.count, state, state_dim);
}

}  // namespace safepilco

#endif  // SAFEPILCO_SAFETY_GATE_H_
