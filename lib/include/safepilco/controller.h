// The facade a firmware calls: configure once with the plant's dims, the hardware action bounds
// and the compiled-in fallback controller; load blobs (A/B slots) whenever they arrive; call
// step() once per control period.
#ifndef SAFEPILCO_CONTROLLER_H_
#define SAFEPILCO_CONTROLLER_H_

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "safepilco/blob_error.h"
#include "safepilco/blob_loader.h"
#include "safepilco/config.h"
#include "safepilco/safe_set.h"
#include "safepilco/safety_gate.h"

namespace safepilco {

// Compiled-in fallback: u = offset + gain (x - setpoint), clamped to the action bounds. With the
// default zero gain it is the constant action `offset`; with a stabilising gain (e.g. LQR) it
// holds an unstable plant. With a non-finite state only `offset` is applied.
struct FallbackController {
  float offset[kMaxActionDim] = {};
  float gain[kMaxActionDim][kMaxStateDim] = {};
  float setpoint[kMaxStateDim] = {};
};

// What the predictive gate does with a policy action whose predicted risk exceeds the blob's
// epsilon (docs/runtime.md, "Predictive gate").
enum class PredictiveGate : std::uint8_t {
  kOff = 0,       // no prediction: the blob's model, if any, is not used (the default)
  kFallback = 1,  // run the fallback instead
  kShrink = 2,    // u <- u_fb + (u - u_fb) / 2 up to max_halvings times until acceptable, else fall back
};

class Controller;

// The predictive gate's part of a step (judge the action, fall back or shrink, count):
// safepilco::predictive_gate_step (predictive_gate.h). A pointer in the configuration, so that a
// firmware without the predictive gate links none of its code (the prediction, the probability,
// the shrinking search).
using PredictiveStep = StepStatus (*)(Controller& controller, StepStatus status, const LoadedBlob& blob,
                                      const GateModel& model, const float* lo, const float* hi, const float* state,
                                      float* action);

struct ControllerConfig {
  std::uint8_t state_dim = 0;  // the plant's; a blob must match exactly
  std::uint8_t action_dim = 0;
  float action_lo[kMaxActionDim] = {};  // hardware action bounds: nothing outside is ever output
  float action_hi[kMaxActionDim] = {};
  FallbackController fallback;
  SafeSet safe_set;                   // the firmware's own envelope, checked in addition to the blob's
  bool accept_forced_export = false;  // install blobs exported with risk > threshold (--force)?
  // Predictive gate: the firmware's storage for a v2 blob's dynamics model, one per A/B slot
  // (gate_models[0], gate_models[1]; a GateModel is large, so the Controller does not embed it).
  // gate_models and predictive_step are required (non-null) unless predictive is kOff; with kOff
  // ignored.
  PredictiveGate predictive = PredictiveGate::kOff;
  std::uint8_t max_halvings = 4;  // kShrink: at most this many halvings (1 .. 16)
  GateModel* gate_models = nullptr;
  PredictiveStep predictive_step = nullptr;  // &safepilco::predictive_gate_step
};

enum class ConfigError : std::uint8_t {
  kOk = 0,
  kBadDims,        // 0 or above capacity
  kBadBounds,      // non-finite or lo > hi
  kBadFallback,    // non-finite, or offset outside the bounds
  kBadSafeSet,     // too many clauses/literals, dim out of range, unknown relation, NaN bound
  kBadPredictive,  // unknown mode, no gate_models storage or risk, or max_halvings outside 1 .. 16
};

ConfigError validate(const ControllerConfig& config);

class Controller {
 public:
  // An invalid config is a firmware bug: it calls safepilco_assert_failed().
  explicit Controller(const ControllerConfig& config);

  // Validates the blob into the inactive slot and, only if it is valid and fits this plant,
  // switches to it atomically. A refused blob leaves the active policy (or none) untouched.
  // step() may preempt load(); load() must not preempt step().
  LoadResult load(const std::uint8_t* blob, std::size_t size);

  // One control step: state[0 .. state_dim) in, action[0 .. action_dim) out, always inside the
  // action bounds and finite.
  StepStatus step(const float* state, float* action);

  void reset_latch() { latched_ = false; }
  // Forget the active blob: the fallback runs until the next successful load().
  void clear_policy() { active_.store(nullptr, std::memory_order_release); }

  bool has_policy() const { return active_.load(std::memory_order_acquire) != nullptr; }
  const BlobMetadata* active_metadata() const;  // nullptr without a policy
  bool latched() const { return latched_; }
  const GateCounters& counters() const { return counters_; }
  // The predictive gate's risk of the policy's action at the last judged step (a step that
  // raised counters().predictive_checks); 0 before any.
  float last_predicted_risk() const { return last_predicted_risk_; }
  // The risk of the step just taken, from counters().predictive_checks read before it: the
  // gate's risk of the policy's action, NaN when the gate did not judge that step (gate off, no
  // model, or the fallback ran). What eval and the PIL server report per step.
  float step_risk(std::uint32_t checks_before) const {
    return counters_.predictive_checks != checks_before ? last_predicted_risk_
                                                        : std::numeric_limits<float>::quiet_NaN();
  }
  const ControllerConfig& config() const { return config_; }

 private:
  // One literal of the effective safe set, prepared for the step: every relation becomes the
  // interval test lo <= x <= hi (open sides are +-Inf), and the literal says where the walk goes
  // next in either case: the next literal of its clause, the first literal of the next clause
  // (this clause holds), or kSetFails. For kOutside the two are swapped. A NaN coordinate is not
  // inside any interval, exactly as the relations of safe_set.h treat it.
  static constexpr std::uint8_t kSetFails = 0xFF;
  struct GateLiteral {
    float lo = 0.0f;
    float hi = 0.0f;
    std::uint8_t dim = 0;
    std::uint8_t next_if_inside = kSetFails;  // literal index; literal_count: the set holds
    std::uint8_t next_if_outside = kSetFails;
  };
  static_assert(2 * kMaxClauses * kMaxLiteralsPerClause < kSetFails, "literal indices must fit below kSetFails");

  // What a step needs besides the policy, prepared when a blob is installed: the effective
  // action bounds (hardware intersected with the blob's), the effective safe set (firmware
  // clauses followed by the blob's) as a flat literal list, and whether the slew limit applies.
  // `bare_` is the same without a blob.
  struct GateView {
    float lo[kMaxActionDim] = {};
    float hi[kMaxActionDim] = {};
    std::uint8_t literal_count = 0;
    bool slew_limit = false;
    bool policy_propagates_non_finite = false;  // linear policy without slew limit: the fast path
    GateLiteral literals[2 * kMaxClauses * kMaxLiteralsPerClause] = {};

    void combine(const SafeSet& firmware, const SafeSet* blob, std::size_t state_dim);
    void append(const SafeSet& set, std::size_t state_dim);
    bool holds(const float* state) const;
  };

  struct Slot {
    GateView view;                     // first: the step's flags and literals at small offsets
    const GateModel* model = nullptr;  // the predictive gate's model, when enabled and present
    LoadedBlob blob;
  };

  LoadResult install(Slot& slot) const;
  void run_fallback(const LoadedBlob* blob, const float* state, bool state_finite, float* action) const;
  FallbackReason check_state(const LoadedBlob* blob, const GateView& view, const float* state);
  bool accept_unadjusted(const GateView& view, std::size_t U, const float* action);
  __attribute__((noinline)) StepStatus checked_step(const Slot* active, const float* state, float* action,
                                                    bool evaluated);
  StepStatus finish(StepStatus status, const Slot* active, const GateView& view, const float* state, float* action);
  friend StepStatus predictive_gate_step(Controller& controller, StepStatus status, const LoadedBlob& blob,
                                         const GateModel& model, const float* lo, const float* hi, const float* state,
                                         float* action);

  // What every step touches comes first: small offsets from `this` (a VLDR/VSTR reaches 1020 B).
  std::atomic<const Slot*> active_{nullptr};  // one of slots_, or none; a pointer, so step() does no indexing
  bool latched_ = false;
  bool has_previous_ = false;
  float previous_[kMaxActionDim] = {};
  GateCounters counters_;
  float last_predicted_risk_ = 0.0f;
  ControllerConfig config_;
  Slot slots_[2];
  GateView bare_;
};

}  // namespace safepilco

#endif  // SAFEPILCO_CONTROLLER_H_
