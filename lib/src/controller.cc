// Controller set-up and blob installation (cold path; the per-step code is controller_step.cc).
#include "safepilco/controller.h"

#include <cstring>
#include <limits>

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
      if (lit.dim >= state_dim || rel < static_cast<std::uint8_t>(Relation::kInside) ||
          rel > static_cast<std::uint8_t>(Relation::kAtLeast) || !finite(lit.lo) || !finite(lit.hi)) {
        return false;
      }
      if ((lit.relation == Relation::kInside || lit.relation == Relation::kOutside) && lit.lo > lit.hi) return false;
    }
  }
  return true;
}

LoadResult refuse(BlobError error, BlobField field, std::size_t index = 0) {
  return LoadResult{error, field, static_cast<std::uint16_t>(index), 0};
}

}  // namespace

void Controller::GateView::append(const SafeSet& set, std::size_t state_dim) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  for (std::size_t c = 0; c < set.count; ++c) {
    const Clause& clause = set.clauses[c];
    const std::size_t first = literal_count;
    // An empty clause never holds: one literal whose interval no value is in.
    const std::size_t count = clause.count == 0 ? 1 : clause.count;
    const auto clause_holds = static_cast<std::uint8_t>(first + count);  // the next clause
    for (std::size_t l = 0; l < count; ++l) {
      const auto next_literal = static_cast<std::uint8_t>(l + 1 < count ? first + l + 1 : kSetFails);
      GateLiteral& out = literals[literal_count++];
      out = GateLiteral{kInf, -kInf, 0, kSetFails, next_literal};  // never holds
      if (l >= clause.count || clause.literals[l].dim >= state_dim) continue;
      const Literal& literal = clause.literals[l];
      out.dim = literal.dim;
      out.next_if_inside = clause_holds;
      switch (literal.relation) {
        case Relation::kInside: out.lo = literal.lo, out.hi = literal.hi; break;
        case Relation::kOutside:
          out.lo = literal.lo, out.hi = literal.hi;
          out.next_if_inside = next_literal, out.next_if_outside = clause_holds;
          break;
        case Relation::kAtMost: out.lo = -kInf, out.hi = literal.hi; break;
        case Relation::kAtLeast: out.lo = literal.lo, out.hi = kInf; break;
      }
    }
  }
}

void Controller::GateView::combine(const SafeSet& firmware, const SafeSet* blob, std::size_t state_dim) {
  literal_count = 0;
  append(firmware, state_dim);
  if (blob != nullptr) append(*blob, state_dim);
}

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
  const auto mode = static_cast<std::uint8_t>(config.predictive);
  if (mode > static_cast<std::uint8_t>(PredictiveGate::kShrink)) return ConfigError::kBadPredictive;
  if (config.predictive != PredictiveGate::kOff &&
      (config.gate_models == nullptr || config.predictive_step == nullptr || config.max_halvings < 1 ||
       config.max_halvings > 16)) {
    return ConfigError::kBadPredictive;
  }
  return ConfigError::kOk;
}

Controller::Controller(const ControllerConfig& config) : config_(config) {
  if (validate(config) != ConfigError::kOk) safepilco_assert_failed();
  std::memcpy(bare_.lo, config_.action_lo, sizeof bare_.lo);
  std::memcpy(bare_.hi, config_.action_hi, sizeof bare_.hi);
  bare_.combine(config_.safe_set, nullptr, config_.state_dim);
}

const BlobMetadata* Controller::active_metadata() const {
  const Slot* active = active_.load(std::memory_order_acquire);
  return active == nullptr ? nullptr : &active->blob.metadata;
}

// Checks that a valid blob fits this firmware and prepares the slot's bounds and safe set.
LoadResult Controller::install(Slot& slot) const {
  const LoadedBlob& blob = slot.blob;
  if (blob.policy.state_dim != config_.state_dim) return refuse(BlobError::kDimsMismatch, BlobField::kStateDim);
  if (blob.policy.action_dim != config_.action_dim) return refuse(BlobError::kDimsMismatch, BlobField::kActionDim);
  if (blob.metadata.export_forced && !config_.accept_forced_export) {
    return refuse(BlobError::kForcedExportRefused, BlobField::kMetadataFlags);
  }
  const GateSettings& g = blob.gate;
  const bool tighter = (g.flags & blob::gate::kFlagActionBounds) != 0;
  for (std::size_t a = 0; a < config_.action_dim; ++a) {
    const auto i = static_cast<Eigen::Index>(a);
    float lo = config_.action_lo[a], hi = config_.action_hi[a];
    if (tighter) {  // the blob may tighten the hardware bounds, never widen them
      lo = g.action_lo(i) > lo ? g.action_lo(i) : lo;
      hi = g.action_hi(i) < hi ? g.action_hi(i) : hi;
      if (lo > hi) return refuse(BlobError::kBoundsOutsideHardware, BlobField::kActionLo, a);
    }
    if (g.fallback_kind == blob::FallbackKind::kConstant && (g.fallback_action(i) < lo || g.fallback_action(i) > hi)) {
      return refuse(BlobError::kFallbackOutsideBounds, BlobField::kFallbackAction, a);
    }
    slot.view.lo[a] = lo;
    slot.view.hi[a] = hi;
  }
  slot.view.combine(config_.safe_set, &g.safe_set, config_.state_dim);
  slot.view.slew_limit = (g.flags & blob::gate::kFlagSlewLimit) != 0;
  // The predictive gate judges every policy action: such a blob never takes the fast path.
  const std::size_t index = &slot == &slots_[0] ? 0 : 1;
  const GateModel* model = config_.predictive != PredictiveGate::kOff ? &config_.gate_models[index] : nullptr;
  slot.model = model != nullptr && model->present() ? model : nullptr;
  slot.view.policy_propagates_non_finite =
      blob.policy.kind == blob::PolicyKind::kLinear && !slot.view.slew_limit && slot.model == nullptr;
  return {};
}

LoadResult Controller::load(const std::uint8_t* data, std::size_t size) {
  const Slot* active = active_.load(std::memory_order_acquire);
  const std::size_t target = active == &slots_[0] ? 1 : 0;
  GateModel* model = config_.predictive != PredictiveGate::kOff ? &config_.gate_models[target] : nullptr;
  LoadResult result = load_blob(data, size, &slots_[target].blob, model);
  if (result.ok()) result = install(slots_[target]);
  if (!result.ok()) {
    ++counters_.blobs_rejected;
    return result;
  }
  active_.store(&slots_[target], std::memory_order_release);
  ++counters_.blobs_accepted;
  return result;
}

}  // namespace safepilco
