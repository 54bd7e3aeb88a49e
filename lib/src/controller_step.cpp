// The per-step path of the Controller: gate checks, policy or fallback, slew limit, bounds.
#include "safepilco/controller.h"

namespace safepilco {
namespace {

bool finite(float v) { return v - v == 0.0f; }

}  // namespace

void Controller::run_fallback(const LoadedBlob* blob, const float* state, bool state_finite, float* action) const {
  const std::size_t D = config_.state_dim;
  const bool constant = blob != nullptr && blob->gate.fallback_kind == blob::FallbackKind::kConstant;
  for (std::size_t a = 0; a < config_.action_dim; ++a) {
    if (constant) {
      action[a] = blob->gate.fallback_action.data()[a];
      continue;
    }
    float u = config_.fallback.offset[a];
    if (state_finite) {
      for (std::size_t d = 0; d < D; ++d) u += config_.fallback.gain[a][d] * (state[d] - config_.fallback.setpoint[d]);
    }
    // A huge state can still overflow the feedback term: keep the constant part then.
    action[a] = finite(u) ? u : config_.fallback.offset[a];
  }
}

StepStatus Controller::step(const float* state, float* action) {
  ++counters_.steps;
  const std::uint8_t active = active_.load(std::memory_order_acquire);
  const LoadedBlob* blob = active != kNoSlot ? &slots_[active].blob : nullptr;
  const GateView& view = blob != nullptr ? slots_[active].view : bare_;
  const std::size_t D = config_.state_dim, U = config_.action_dim;
  StepStatus status;
  const bool state_finite = all_finite(state, D);
  if (!state_finite) {
    status.fallback = FallbackReason::kNonFiniteState;
    ++counters_.non_finite_state;
  } else if (!clauses_hold(view.clauses, view.clause_count, state, D)) {
    latched_ = true;
    status.fallback = FallbackReason::kOutsideSafeSet;
    ++counters_.outside_safe_set;
  } else if (latched_) {
    status.fallback = FallbackReason::kLatched;
    ++counters_.latched;
  } else if (blob == nullptr) {
    status.fallback = FallbackReason::kNoPolicy;
    ++counters_.no_policy;
  } else {
    blob->policy.evaluate(state, action);
    if (!all_finite(action, U)) {
      status.fallback = FallbackReason::kNonFiniteAction;
      ++counters_.non_finite_action;
    }
  }

  if (status.fallback != FallbackReason::kNone) {
    run_fallback(blob, state, state_finite, action);
  } else if (has_previous_ && (blob->gate.flags & blob::gate::kFlagSlewLimit) != 0) {
    const float* limit = blob->gate.slew_limit.data();
    bool limited = false;
    for (std::size_t a = 0; a < U; ++a) {
      const float lo = previous_[a] - limit[a], hi = previous_[a] + limit[a];
      if (action[a] < lo || action[a] > hi) {
        action[a] = action[a] < lo ? lo : hi;
        limited = true;
      }
    }
    if (limited) {
      status.adjustments |= kAdjustSlewLimited;
      ++counters_.slew_limited;
    }
  }
  bool clamped = false;
  for (std::size_t a = 0; a < U; ++a) {
    if (action[a] < view.lo[a] || action[a] > view.hi[a]) {
      action[a] = action[a] < view.lo[a] ? view.lo[a] : view.hi[a];
      clamped = true;
    }
    previous_[a] = action[a];
  }
  if (clamped) {
    status.adjustments |= kAdjustClamped;
    ++counters_.clamped;
  }
  has_previous_ = true;
  status.latched = latched_;
  return status;
}

}  // namespace safepilco
