// The linear fast path of Controller::step (literals, policy and bounds inlined, the state's
// finiteness proven by the action) against the general path, for every state dimension the
// capacity allows and one or several actions:
//   - its action is exactly Policy::evaluate's (the same kernel), also when the bounds clamp it;
//   - NaN, +Inf and -Inf in every state coordinate (also one the policy gives zero weight, and
//     behind a kOutside literal, which NaN passes) give kNonFiniteState, the constant fallback,
//     no latch, and exactly one counter;
//   - the prepared literal walk decides like safe_set_contains() on random safe sets.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <new>

#include "harness.h"
#include "rng.h"
#include "safepilco/blob_encoder.h"
#include "safepilco/blob_loader.h"
#include "safepilco/controller.h"
#include "spec.h"

using safepilco::Controller;
using safepilco::ControllerConfig;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kFallbackOffset = 0.125f;

std::uint8_t buffer[4096];
safepilco::LoadedBlob loaded;

// One Controller at a time, rebuilt for each configuration (it is large: static storage).
alignas(Controller) unsigned char storage[sizeof(Controller)];
Controller* current = nullptr;
Controller& fresh(const ControllerConfig& config) {
  if (current != nullptr) current->~Controller();
  current = new (storage) Controller(config);
  return *current;
}

ControllerConfig config_for(const Spec& spec, float bound) {
  ControllerConfig c;
  c.state_dim = static_cast<std::uint8_t>(spec.D);
  c.action_dim = static_cast<std::uint8_t>(spec.U);
  for (std::size_t a = 0; a < spec.U; ++a) {
    c.action_lo[a] = -bound;
    c.action_hi[a] = bound;
    c.fallback.offset[a] = kFallbackOffset;
    c.fallback.gain[a][0] = 1.0f;  // only the constant part may be applied to a non-finite state
  }
  return c;
}

// Encodes `spec`, installs it in a fresh Controller and parses it into `loaded` as well.
Controller* install(const Spec& spec, const ControllerConfig& config) {
  const safepilco::EncodeResult encoded = safepilco::encode_blob(contents_of(spec), buffer, sizeof buffer);
  if (!encoded.ok()) return nullptr;
  Controller& c = fresh(config);
  if (!c.load(buffer, encoded.size).ok() || !safepilco::load_blob(buffer, encoded.size, &loaded).ok()) return nullptr;
  return &c;
}

Spec linear_spec(std::size_t D, std::size_t U) {
  char name[24];
  std::snprintf(name, sizeof name, "fast-D%uU%u", static_cast<unsigned>(D), static_cast<unsigned>(U));
  return make_spec(SizeCase{name, D, U, 0}, 4321u + static_cast<std::uint32_t>(10 * D + U));
}

void random_state(const Spec& spec, Rng& rng, float* x) {
  for (std::size_t d = 0; d < spec.D; ++d)
    x[d] = static_cast<float>(spec.input_mean[d] + 1.5 * spec.input_scale[d] * rng.normal());
}

// The fast path's action equals Policy::evaluate's, unclamped (wide bounds) and clamped.
void check_matches_evaluate(std::size_t D, std::size_t U) {
  const Spec spec = linear_spec(D, U);
  Rng rng(7u + static_cast<std::uint32_t>(D));
  std::size_t wrong = 0, clamped = 0;
  for (const float bound : {1000.0f, 0.5f}) {
    Controller* c = install(spec, config_for(spec, bound));
    if (c == nullptr) {
      harness::check(false, "D=%u U=%u: blob installed", static_cast<unsigned>(D), static_cast<unsigned>(U));
      return;
    }
    for (int k = 0; k < 32; ++k) {
      float x[safepilco::kMaxStateDim], u[safepilco::kMaxActionDim], ref[safepilco::kMaxActionDim];
      random_state(spec, rng, x);
      const safepilco::StepStatus s = c->step(x, u);
      loaded.policy.evaluate(x, ref);
      bool any_clamped = false;
      for (std::size_t a = 0; a < U; ++a) {
        const float expected = ref[a] < -bound ? -bound : (ref[a] > bound ? bound : ref[a]);
        any_clamped |= expected != ref[a];
        wrong += u[a] != expected;
      }
      clamped += any_clamped;
      wrong += !s.used_policy() || ((s.adjustments & safepilco::kAdjustClamped) != 0) != any_clamped;
    }
  }
  harness::check(wrong == 0 && clamped > 0, "D=%u U=%u: step's action == Policy::evaluate's (%u of 32 clamped)",
                 static_cast<unsigned>(D), static_cast<unsigned>(U), static_cast<unsigned>(clamped));
}

// NaN and +-Inf in every coordinate; `zero_weight`: that coordinate's weights are 0, so only
// 0 * NaN = 0 * Inf = NaN makes the action non-finite; `outside_literal`: the firmware envelope
// is a kOutside literal on that coordinate, which a NaN passes.
void check_non_finite(std::size_t D, std::size_t U, bool zero_weight, bool outside_literal) {
  std::size_t wrong = 0, steps = 0;
  for (std::size_t d = 0; d < D; ++d) {
    Spec spec = linear_spec(D, U);
    if (zero_weight) {
      for (std::size_t a = 0; a < U; ++a) spec.weights[a * D + d] = 0.0f;
    }
    ControllerConfig config = config_for(spec, 1000.0f);
    if (outside_literal) {
      config.safe_set.count = 1;
      config.safe_set.clauses[0].count = 1;
      config.safe_set.clauses[0].literals[0] = {static_cast<std::uint8_t>(d), safepilco::Relation::kOutside, 1e6f,
                                                2e6f};
    }
    Controller* c = install(spec, config);
    if (c == nullptr) {
      ++wrong;
      continue;
    }
    for (const float bad : {kNaN, kInf, -kInf}) {
      float x[safepilco::kMaxStateDim], u[safepilco::kMaxActionDim];
      for (std::size_t i = 0; i < D; ++i) x[i] = spec.input_mean[i];
      x[d] = bad;
      const safepilco::StepStatus s = c->step(x, u);
      ++steps;
      bool ok =
          s.fallback == safepilco::FallbackReason::kNonFiniteState && !s.latched && !c->latched() && s.adjustments == 0;
      for (std::size_t a = 0; a < U; ++a) ok &= u[a] == kFallbackOffset;
      wrong += !ok;
    }
    const safepilco::GateCounters& k = c->counters();
    wrong += !(k.non_finite_state == 3 && k.steps == 3 && k.outside_safe_set == 0 && k.non_finite_action == 0 &&
               k.latched == 0 && k.clamped == 0);
    // Afterwards a finite state runs the policy: nothing was latched.
    float x[safepilco::kMaxStateDim], u[safepilco::kMaxActionDim];
    for (std::size_t i = 0; i < D; ++i) x[i] = spec.input_mean[i];
    wrong += !c->step(x, u).used_policy();
  }
  harness::check(wrong == 0, "D=%u U=%u%s%s: NaN/+-Inf in each of the %u coordinates -> non-finite state (%u steps)",
                 static_cast<unsigned>(D), static_cast<unsigned>(U), zero_weight ? ", zero weight" : "",
                 outside_literal ? ", behind an outside-literal" : "", static_cast<unsigned>(D),
                 static_cast<unsigned>(steps));
}

safepilco::Literal random_literal(Rng& rng, std::size_t D) {
  safepilco::Literal l;
  l.dim = static_cast<std::uint8_t>(rng.next() % D);
  l.relation =
      static_cast<safepilco::Relation>(static_cast<std::uint8_t>(safepilco::Relation::kInside) + rng.next() % 4);
  const float a = static_cast<float>(rng.uniform(-2.0, 2.0)), b = static_cast<float>(rng.uniform(-2.0, 2.0));
  l.lo = a < b ? a : b;
  l.hi = a < b ? b : a;
  return l;
}

safepilco::SafeSet random_set(Rng& rng, std::size_t D) {
  safepilco::SafeSet set;
  set.count = static_cast<std::uint8_t>(rng.next() % (safepilco::kMaxClauses + 1));
  for (std::size_t c = 0; c < set.count; ++c) {
    set.clauses[c].count = static_cast<std::uint8_t>(1 + rng.next() % safepilco::kMaxLiteralsPerClause);
    for (std::size_t l = 0; l < set.clauses[c].count; ++l) set.clauses[c].literals[l] = random_literal(rng, D);
  }
  return set;
}

// The effective safe set is the firmware's AND the blob's: the step must decide like the
// reference evaluator on both, for the fast path (linear) and the general path (slew limit).
void check_random_safe_sets(bool slew) {
  constexpr std::size_t D = 4;
  Rng rng(slew ? 2024u : 1999u);
  std::size_t wrong = 0, inside = 0, total = 0;
  for (int trial = 0; trial < 60; ++trial) {
    Spec spec = linear_spec(D, 1);
    for (std::size_t d = 0; d < D; ++d) spec.input_mean[d] = 0.0f;
    spec.safe_set = random_set(rng, D);
    spec.has_slew = slew;
    spec.slew[0] = 100.0f;
    ControllerConfig config = config_for(spec, 1000.0f);
    config.safe_set = random_set(rng, D);
    Controller* c = install(spec, config);
    if (c == nullptr) {
      ++wrong;
      continue;
    }
    for (int k = 0; k < 40; ++k) {
      float x[D], u[1];
      for (std::size_t d = 0; d < D; ++d) x[d] = static_cast<float>(rng.uniform(-2.5, 2.5));
      c->reset_latch();
      const safepilco::StepStatus s = c->step(x, u);
      const bool expected =
          safepilco::safe_set_contains(config.safe_set, x, D) && safepilco::safe_set_contains(spec.safe_set, x, D);
      inside += expected;
      ++total;
      wrong += expected ? !s.used_policy() : !(s.fallback == safepilco::FallbackReason::kOutsideSafeSet && s.latched);
    }
  }
  harness::check(wrong == 0 && inside > total / 10 && inside < total - total / 10,
                 "%s path: %u random states in random safe sets decided like safe_set_contains (%u inside)",
                 slew ? "general (slew limit)" : "fast (linear)", static_cast<unsigned>(total),
                 static_cast<unsigned>(inside));
}

}  // namespace

int main() {
  for (std::size_t D = 1; D <= safepilco::kMaxStateDim; ++D) {
    check_matches_evaluate(D, 1);
    check_matches_evaluate(D, safepilco::kMaxActionDim);
    for (const bool zero_weight : {false, true}) {
      for (const bool outside_literal : {false, true}) check_non_finite(D, 1, zero_weight, outside_literal);
    }
    check_non_finite(D, safepilco::kMaxActionDim, true, true);
  }
  check_random_safe_sets(false);
  check_random_safe_sets(true);
  return harness::finish();
}
