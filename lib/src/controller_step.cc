// The per-step path of the Controller: gate checks, policy or fallback, slew limit, bounds.
//
// The common case of a linear policy (finite state inside the safe set, policy installed, not
// latched, finite action within the bounds, no slew limit) runs straight through step(): the
// prepared literals, the policy and one bounds compare per action, inlined. Any other case, and
// every RBF or slew-limited step, takes checked_step(): the documented checks in their order,
// which give the reason codes and counters.
#include "safepilco/controller.h"

#include "linear_actions.h"

namespace safepilco {
namespace {

bool finite(float v) { return v - v == 0.0f; }

}  // namespace

inline __attribute__((always_inline)) bool Controller::GateView::holds(const float* state) const {
  const std::size_t n = literal_count;
  std::size_t i = 0;
  while (i < n) {  // ends at n (every clause held) or at kSetFails (> n: a clause failed)
    const GateLiteral& literal = literals[i];
    const float x = state[literal.dim];
    i = literal.lo <= x && x <= literal.hi ? literal.next_if_inside : literal.next_if_outside;
  }
  return i == n;
}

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

// Why the policy may not run on this state (kNone: it may), with its counter and the latch.
// Inlined into step(): its only caller.
inline __attribute__((always_inline)) FallbackReason Controller::check_state(const LoadedBlob* blob,
                                                                             const GateView& view, const float* state) {
  if (!all_finite(state, config_.state_dim)) {
    ++counters_.non_finite_state;
    return FallbackReason::kNonFiniteState;
  }
  if (!view.holds(state)) {
    latched_ = true;
    ++counters_.outside_safe_set;
    return FallbackReason::kOutsideSafeSet;
  }
  if (latched_) {
    ++counters_.latched;
    return FallbackReason::kLatched;
  }
  if (blob == nullptr) {
    ++counters_.no_policy;
    return FallbackReason::kNoPolicy;
  }
  return FallbackReason::kNone;
}

// The predicted next state's probability of leaving the blob's safe set is at most its epsilon.
// The general tail of a step: the action check, fallback, slew limit, bounds and the predictive gate.
StepStatus Controller::finish(StepStatus status, const Slot* active, const GateView& view, const float* state,
                              float* action) {
  const LoadedBlob* blob = active != nullptr ? &active->blob : nullptr;
  const std::size_t U = config_.action_dim;
  if (status.fallback == FallbackReason::kNone && !all_finite(action, U)) {
    status.fallback = FallbackReason::kNonFiniteAction;
    ++counters_.non_finite_action;
  }
  if (status.fallback != FallbackReason::kNone) {
    run_fallback(blob, state, status.fallback != FallbackReason::kNonFiniteState, action);
  } else if (has_previous_ && view.slew_limit) {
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
  }
  if (clamped) {
    status.adjustments |= kAdjustClamped;
    ++counters_.clamped;
  }
  // Predictive gate: the policy's action as it would be applied (limited and clamped) is judged
  // by the model; the state is finite and inside the safe set here (check_state).
  if (status.fallback == FallbackReason::kNone && active != nullptr && active->model != nullptr) {
    status = config_.predictive_step(*this, status, active->blob, *active->model, view.lo, view.hi, state, action);
  }
  for (std::size_t a = 0; a < U; ++a) previous_[a] = action[a];
  has_previous_ = true;
  status.latched = latched_;
  return status;
}

// The fast path's last check: every action finite and inside the bounds (NaN fails both
// compares). On success the action becomes the previous one, also without a slew limit: a blob
// loaded later may have one, and its first step is limited against what was really applied.
inline __attribute__((always_inline)) bool Controller::accept_unadjusted(const GateView& view, std::size_t U,
                                                                         const float* action) {
  for (std::size_t a = 0; a < U; ++a) {
    if (!(action[a] >= view.lo[a] && action[a] <= view.hi[a])) return false;
  }
  for (std::size_t a = 0; a < U; ++a) previous_[a] = action[a];
  has_previous_ = true;
  return true;
}

// The fast path of step(): a linear policy without slew limit (policy_propagates_non_finite), not
// latched. Everything it needs is inlined here (literals, policy, sine, bounds), so the common
// step is one function; the rest is checked_step().
StepStatus Controller::step(const float* state, float* action) {
  ++counters_.steps;
  const Slot* active = active_.load(std::memory_order_acquire);
  bool evaluated = false;
  if (active != nullptr && active->view.policy_propagates_non_finite && !latched_ && active->view.holds(state)) {
    // Why the finiteness pass over the state may be skipped here: a linear policy's action is
    // NaN or Inf whenever the state is. centred_dot() has a multiply-add for every coordinate
    // d < D, also one whose weight is 0; x - mu, w * NaN, w * Inf and 0 * Inf are non-finite, a
    // non-finite term keeps the sum non-finite (Inf - Inf is NaN), fast_sinf of NaN or +-Inf is
    // NaN and e * NaN is NaN. So a finite action inside the bounds proves the state finite.
    // Literals read a non-finite state harmlessly; checked_step() then names the reason.
    // A single action (the common plant) is inlined with U as a constant: no loops around the
    // policy and the bounds. More actions call the same kernel through Policy::evaluate, so that
    // this frame stays small for the checked path below.
    const std::size_t U = config_.action_dim;
    if (U == 1) {
      linear_actions(active->blob.policy, 1, state, action);
    } else {
      active->blob.policy.evaluate(state, action);
    }
    if (accept_unadjusted(active->view, U, action)) return StepStatus{};
    evaluated = true;
  }
  return checked_step(active, state, action, evaluated);
}

// Every step the fast path did not accept: the checks in their documented order. `evaluated`:
// the fast path already wrote the policy's action (it is not evaluated a second time).
StepStatus Controller::checked_step(const Slot* active, const float* state, float* action, bool evaluated) {
  const LoadedBlob* blob = active != nullptr ? &active->blob : nullptr;
  const GateView& view = active != nullptr ? active->view : bare_;
  StepStatus status;
  status.fallback = check_state(blob, view, state);
  if (status.fallback == FallbackReason::kNone) {
    if (!evaluated) blob->policy.evaluate(state, action);
    if (!view.slew_limit && active->model == nullptr && accept_unadjusted(view, config_.action_dim, action)) {
      return status;  // latched_ is false
    }
  }
  return finish(status, active, view, state, action);
}

}  // namespace safepilco
