#include "safepilco/controller.h"

#include "safepilco/eigen.h"

namespace safepilco {
namespace {

bool finite(float v) { return v - v == 0.0f; }

bool safe_set_valid(const SafeSet& set, std::size_t state_dim) {
  if (set.count > kMaxClauses) return false;
  for (std::size_t c = 0; c < set.count; ++c) {
    const Clause& clause = set.clauses[c];
    if (clause.count == 0 || clause.count > kMaxLiteralsPerClause) return false;
    for (std::size_t l = 0; l < clause.count; ++l) {
      const Literal& lit = clause.literals[l];
      const auto rel = static_cast<std::uint8_t>(lit.relation);
      if (lit.dim >= state_dim || rel < 1 || rel > 4 || !finite(lit.lo) || !finite(lit.hi)) return false;
      if ((lit.relation == Relation::kInside || lit.relation == Relation::kOutside) && lit.lo > lit.hi) return false;
    }
  }
  return true;
}

// x clamped to [lo, hi]; sets `clamped` when it moved.
float clamp(float x, float lo, float hi, bool& clamped) {
  if (x < lo) {
    clamped = true;
    return lo;
  }
  if (x > hi) {
    clamped = true;
    return hi;
  }
  return x;
}

}  // namespace

ConfigError validate(const ControllerConfig& config) {
  const std::size_t D = config.state_dim, U = config.action_dim;
  if (D == 0 || D > kMaxStateDim || U == 0 || U > kMaxActionDim) return ConfigError::kBadDims;
  for (std::size_t a = 0; a < U; ++a) {
    const float lo = config.action_lo[a], hi = config.action_hi[a];
    if (!finite(lo) || !finite(hi) || lo > hi) return ConfigError::kBadBounds;
    const float u0 = config.fallback.offset[a];
    if (!finite(u0) || u0 < lo || u0 > hi) return ConfigError::kBadFallback;
    for (std::size_t d = 0; d < D; ++d) {
      if (!finite(config.fallback.gain[a][d])) return ConfigError::kBadFallback;
    }
  }
  for (std::size_t d = 0; d < D; ++d) {
    if (!finite(config.fallback.setpoint[d])) return ConfigError::kBadFallback;
  }
  if (!safe_set_valid(config.safe_set, D)) return ConfigError::kBadSafeSet;
  return ConfigError::kOk;
}

Controller::Controller(const ControllerConfig& config) : config_(config) {
  if (validate(config) != ConfigError::kOk) safepilco_assert_failed();
}

const BlobMetadata* Controller::active_metadata() const {
  const std::uint8_t active = active_.load(std::memory_order_acquire);
  return active == kNoSlot ? nullptr : &slots_[active].metadata;
}

LoadResult Controller::check_fits(const LoadedBlob& blob) const {
  const Policy& p = blob.policy;
  if (p.state_dim != config_.state_dim) return {BlobError::kDimsMismatch, BlobField::kStateDim, 0, blob::header::kSize + blob::policy::kStateDim};
  if (p.action_dim != config_.action_dim) return {BlobError::kDimsMismatch, BlobField::kActionDim, 0, blob::header::kSize + blob::policy::kActionDim};
  if (blob.metadata.export_forced && !config_.accept_forced_export) return {BlobError::kForcedExportRefused, BlobField::kMetadataFlags, 0, 0};
  const GateSettings& g = blob.gate;
  for (std::size_t a = 0; a < config_.action_dim; ++a) {
    const float lo = config_.action_lo[a], hi = config_.action_hi[a];
    if ((g.flags & blob::gate::kFlagActionBounds) != 0 && (g.action_lo[static_cast<Eigen::Index>(a)] > hi || g.action_hi[static_cast<Eigen::Index>(a)] < lo)) {
      return {BlobError::kBoundsOutsideHardware, BlobField::kActionLo, static_cast<std::uint16_t>(a), 0};
    }
    if (g.fallback_kind == blob::FallbackKind::kConstant) {
      const float u0 = g.fallback_action[static_cast<Eigen::Index>(a)];
      if (u0 < lo || u0 > hi) return {BlobError::kFallbackOutsideBounds, BlobField::kFallbackAction, static_cast<std::uint16_t>(a), 0};
    }
  }
  return {};
}

LoadResult Controller::load(const std::uint8_t* data, std::size_t size) {
  const std::uint8_t active = active_.load(std::memory_order_acquire);
  const std::uint8_t target = active == 0 ? 1 : 0;
  LoadResult result = load_blob(data, size, &slots_[target]);
  if (result.ok()) result = check_fits(slots_[target]);
  if (!result.ok()) {
    ++counters_.blobs_rejected;
    return result;
  }
  active_.store(target, std::memory_order_release);
  ++counters_.blobs_accepted;
  return result;
}

std::uint8_t Controller::bound(const LoadedBlob* blob, float* action) const {
  bool clamped = false;
  const bool tighter = blob != nullptr && (blob->gate.flags & blob::gate::kFlagActionBounds) != 0;
  for (std::size_t a = 0; a < config_.action_dim; ++a) {
    float lo = config_.action_lo[a], hi = config_.action_hi[a];
    if (tighter) {
      const float blob_lo = blob->gate.action_lo[static_cast<Eigen::Index>(a)];
      const float blob_hi = blob->gate.action_hi[static_cast<Eigen::Index>(a)];
      lo = blob_lo > lo ? blob_lo : lo;
      hi = blob_hi < hi ? blob_hi : hi;
    }
    action[a] = clamp(action[a], lo, hi, clamped);
  }
  return clamped ? kAdjustClamped : kAdjustNone;
}

void Controller::run_fallback(const LoadedBlob* blob, const float* state, bool state_finite, float* action) const {
  const std::size_t D = config_.state_dim;
  for (std::size_t a = 0; a < config_.action_dim; ++a) {
    if (blob != nullptr && blob->gate.fallback_kind == blob::FallbackKind::kConstant) {
      action[a] = blob->gate.fallback_action[static_cast<Eigen::Index>(a)];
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
  const LoadedBlob* blob = active == kNoSlot ? nullptr : &slots_[active];
  const std::size_t D = config_.state_dim, U = config_.action_dim;
  StepStatus status;
  const bool state_finite = all_finite(state, D);
  if (!state_finite) {
    status.fallback = FallbackReason::kNonFiniteState;
    ++counters_.non_finite_state;
  } else if (!safe_set_contains(config_.safe_set, state, D) ||
             (blob != nullptr && !safe_set_contains(blob->gate.safe_set, state, D))) {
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
  } else {
    ++counters_.policy_steps;
    if (has_previous_ && (blob->gate.flags & blob::gate::kFlagSlewLimit) != 0) {
      bool limited = false;
      const float* limit = blob->gate.slew_limit.data();
      for (std::size_t a = 0; a < U; ++a) {
        action[a] = clamp(action[a], previous_[a] - limit[a], previous_[a] + limit[a], limited);
      }
      if (limited) {
        status.adjustments |= kAdjustSlewLimited;
        ++counters_.slew_limited;
      }
    }
  }
  status.adjustments |= bound(blob, action);
  if ((status.adjustments & kAdjustClamped) != 0) ++counters_.clamped;
  for (std::size_t a = 0; a < U; ++a) previous_[a] = action[a];
  has_previous_ = true;
  status.latched = latched_;
  return status;
}

}  // namespace safepilco
