// The Controller facade and its safety gate: fallback without a policy, A/B slots, refusal of
// blobs that do not fit the firmware, the three constraint forms of the paper, NaN/Inf states,
// the latch, clamping to hardware and blob bounds, the slew limit, counters and reason codes.
#include <cmath>
#include <cstring>
#include <limits>

#include "harness.h"
#include "safepilco/blob_encoder.h"
#include "safepilco/controller.h"
#include "spec.h"
#include "independent_writer.h"

using safepilco::BlobError;
using safepilco::Controller;
using safepilco::ControllerConfig;
using safepilco::FallbackReason;
using safepilco::Relation;
using safepilco::StepStatus;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();
std::uint8_t blob_a[2048];
std::uint8_t blob_b[2048];

// A 4-state, 1-action linear policy whose action is easy to predict: u = 2 sin(x0 / 2).
Spec simple_spec() {
  Spec s;
  s.D = 4, s.U = 1;
  for (std::size_t d = 0; d < 4; ++d) s.input_scale[d] = 1.0f;
  s.amplitude[0] = 2.0f;
  s.weights[0] = 0.5f;
  std::strcpy(s.task, "gate-test");
  return s;
}

ControllerConfig config_4x1() {
  ControllerConfig c;
  c.state_dim = 4;
  c.action_dim = 1;
  c.action_lo[0] = -1.5f;
  c.action_hi[0] = 1.5f;
  c.fallback.offset[0] = 0.1f;
  c.fallback.gain[0][0] = -0.5f;  // u = 0.1 - 0.5 (x0 - 1)
  c.fallback.setpoint[0] = 1.0f;
  return c;
}

std::size_t write(const Spec& s, std::uint8_t* out) { return independent_writer::write(s, out, 2048); }

bool near(float a, double b) { return std::fabs(a - b) <= 1e-6 * (1.0 + std::fabs(b)); }

Controller controller(config_4x1());

void test_no_policy_and_ab_slots() {
  float u = 0.0f;
  float x[4] = {3.0f, 0.0f, 0.0f, 0.0f};
  StepStatus s = controller.step(x, &u);
  harness::check(!controller.has_policy() && s.fallback == FallbackReason::kNoPolicy && near(u, 0.1 - 0.5 * 2.0),
                 "no blob: compiled-in linear fallback runs (u = %.3f)", static_cast<double>(u));
  x[0] = -10.0f;
  s = controller.step(x, &u);
  harness::check(u == 1.5f && (s.adjustments & safepilco::kAdjustClamped) != 0,
                 "fallback output clamped to hardware bounds");

  Spec a = simple_spec();
  std::size_t size_a = write(a, blob_a);
  harness::check(controller.load(blob_a, size_a).ok() && controller.has_policy(), "blob A installed");
  const std::uint64_t id_a = controller.active_metadata()->content_id;
  x[0] = 1.0f;
  s = controller.step(x, &u);
  harness::check(s.used_policy() && near(u, 2.0 * std::sin(0.5)), "policy A runs (u = %.6f)", static_cast<double>(u));

  Spec b = simple_spec();
  b.weights[0] = -0.5f;
  std::strcpy(b.task, "gate-test-b");
  const std::size_t size_b = write(b, blob_b);
  blob_b[size_b / 2] ^= 0x10;
  const safepilco::LoadResult bad = controller.load(blob_b, size_b);
  s = controller.step(x, &u);
  harness::check(bad.error == BlobError::kCrcMismatch && controller.active_metadata()->content_id == id_a &&
                     s.used_policy() && near(u, 2.0 * std::sin(0.5)),
                 "corrupt blob B refused (%s); policy A stays active", safepilco::to_string(bad.error));
  blob_b[size_b / 2] ^= 0x10;
  harness::check(controller.load(blob_b, size_b).ok() && controller.active_metadata()->content_id != id_a &&
                     std::strcmp(controller.active_metadata()->task_name, "gate-test-b") == 0,
                 "good blob B switched in");
  s = controller.step(x, &u);
  harness::check(s.used_policy() && near(u, -2.0 * std::sin(0.5)), "policy B runs");
  // A refused blob after a switch must not touch the active slot either (it parses into the other).
  blob_a[40] ^= 1;
  harness::check(!controller.load(blob_a, size_a).ok(), "corrupt A refused while B active");
  blob_a[40] ^= 1;
  s = controller.step(x, &u);
  harness::check(s.used_policy() && near(u, -2.0 * std::sin(0.5)), "policy B still runs");
  harness::check(controller.counters().blobs_accepted == 2 && controller.counters().blobs_rejected == 2,
                 "load counters: 2 accepted, 2 refused");
  controller.clear_policy();
  s = controller.step(x, &u);
  harness::check(s.fallback == FallbackReason::kNoPolicy, "clear_policy: fallback again");
}

void test_install_checks() {
  // static, like every Controller here: two of 11.8 KB each overflowed the 16 KiB stack (silently
  // into the heap on MPS2, into .bss on the 128 KiB STM32F405).
  static Controller c(config_4x1());
  Spec s = simple_spec();
  s.D = 3;
  std::size_t n = write(s, blob_a);
  harness::check(c.load(blob_a, n).error == BlobError::kDimsMismatch, "blob with 3 states refused by a 4-state plant");
  s = simple_spec();
  s.risk = 0.2f, s.threshold = 0.1f, s.forced = true;
  n = write(s, blob_a);
  harness::check(c.load(blob_a, n).error == BlobError::kForcedExportRefused && !c.has_policy(),
                 "forced export refused by default");
  ControllerConfig accepting = config_4x1();
  accepting.accept_forced_export = true;
  static Controller c2(accepting);
  harness::check(c2.load(blob_a, n).ok(), "forced export accepted when the firmware allows it");
  s = simple_spec();
  s.has_bounds = true, s.action_lo[0] = 1.6f, s.action_hi[0] = 2.0f;
  n = write(s, blob_a);
  harness::check(c.load(blob_a, n).error == BlobError::kBoundsOutsideHardware,
                 "blob bounds disjoint from hardware refused");
  s = simple_spec();
  s.fallback_kind = safepilco::blob::FallbackKind::kConstant, s.fallback[0] = 1.75f;
  n = write(s, blob_a);
  harness::check(c.load(blob_a, n).error == BlobError::kFallbackOutsideBounds,
                 "blob fallback outside hardware bounds refused");

  ControllerConfig bad = config_4x1();
  bad.action_lo[0] = 2.0f;
  harness::check(safepilco::validate(bad) == safepilco::ConfigError::kBadBounds, "config: lo > hi rejected");
  bad = config_4x1();
  bad.fallback.offset[0] = 5.0f;
  harness::check(safepilco::validate(bad) == safepilco::ConfigError::kBadFallback,
                 "config: fallback outside bounds rejected");
  bad = config_4x1();
  bad.state_dim = safepilco::kMaxStateDim + 1;
  harness::check(safepilco::validate(bad) == safepilco::ConfigError::kBadDims, "config: dims above capacity rejected");
  bad = config_4x1();
  bad.safe_set.count = 1;
  bad.safe_set.clauses[0].count = 1;
  bad.safe_set.clauses[0].literals[0] = {4, Relation::kInside, 0.0f, 1.0f};
  harness::check(safepilco::validate(bad) == safepilco::ConfigError::kBadSafeSet,
                 "config: safe-set literal dim out of range rejected");
}

struct StateCase {
  float x[4];
  bool safe;
};

// Runs one constraint form through a fresh Controller whose blob carries `set`.
void check_form(const char* name, const safepilco::SafeSet& set, const StateCase* cases, std::size_t n) {
  static Controller c(config_4x1());
  c.clear_policy();
  Spec s = simple_spec();
  s.safe_set = set;
  const std::size_t size = write(s, blob_a);
  if (!harness::check(c.load(blob_a, size).ok(), "%s: blob with the safe set installed", name)) return;
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < n; ++i) {
    c.reset_latch();
    float u;
    const StepStatus st = c.step(cases[i].x, &u);
    const bool expected =
        cases[i].safe ? st.used_policy() : (st.fallback == FallbackReason::kOutsideSafeSet && st.latched);
    if (!expected) {
      ++wrong;
      harness::note("case %u: x = (%g, %g, %g, %g) reason %d", static_cast<unsigned>(i),
                    static_cast<double>(cases[i].x[0]), static_cast<double>(cases[i].x[1]),
                    static_cast<double>(cases[i].x[2]), static_cast<double>(cases[i].x[3]),
                    static_cast<int>(st.fallback));
    }
  }
  harness::check(wrong == 0, "%s: %u states classified as expected", name, static_cast<unsigned>(n));
}

void test_constraint_forms() {
  // |x1| > a OR |x3| > a (a = 0.5): one clause of two outside-literals (SafeCars).
  safepilco::SafeSet cars;
  cars.count = 1;
  cars.clauses[0].count = 2;
  cars.clauses[0].literals[0] = {1, Relation::kOutside, -0.5f, 0.5f};
  cars.clauses[0].literals[1] = {3, Relation::kOutside, -0.5f, 0.5f};
  const StateCase cars_cases[] = {
      {{0, 0.6f, 0, 0}, true},      {{0, 0, 0, -0.6f}, true}, {{0, -2, 0, 2}, true},       {{0, 0.5f, 0, 0.5f}, false},
      {{0, 0.1f, 0, -0.2f}, false}, {{9, 0, 9, 0}, false},    {{0, 0.50001f, 0, 0}, true},
  };
  check_form("|x1| > a OR |x3| > a", cars, cars_cases, sizeof cars_cases / sizeof cars_cases[0]);
  // |th1| < tmax AND |th2| < tmax: two clauses of one inside-literal each (double pendulum).
  safepilco::SafeSet pendulum;
  pendulum.count = 2;
  pendulum.clauses[0].count = 1;
  pendulum.clauses[0].literals[0] = {0, Relation::kInside, -1.0f, 1.0f};
  pendulum.clauses[1].count = 1;
  pendulum.clauses[1].literals[0] = {2, Relation::kInside, -1.0f, 1.0f};
  const StateCase pendulum_cases[] = {
      {{0, 5, 0, 5}, true},       {{1, 0, -1, 0}, true}, {{1.01f, 0, 0, 0}, false},
      {{0, 0, -1.01f, 0}, false}, {{2, 0, 2, 0}, false},
  };
  check_form("|th1| < tmax AND |th2| < tmax", pendulum, pendulum_cases,
             sizeof pendulum_cases / sizeof pendulum_cases[0]);
  // T_z2 <= 20.5: one at-most literal (building automation).
  safepilco::SafeSet bas;
  bas.count = 1;
  bas.clauses[0].count = 1;
  bas.clauses[0].literals[0] = {1, Relation::kAtMost, 0.0f, 20.5f};
  const StateCase bas_cases[] = {
      {{0, 20.5f, 0, 0}, true},
      {{0, -40, 0, 0}, true},
      {{0, 20.500002f, 0, 0}, false},
      {{0, 35, 0, 0}, false},
  };
  check_form("T_z2 <= 20.5", bas, bas_cases, sizeof bas_cases / sizeof bas_cases[0]);
  // x >= lo: the fourth relation.
  safepilco::SafeSet atleast;
  atleast.count = 1;
  atleast.clauses[0].count = 1;
  atleast.clauses[0].literals[0] = {3, Relation::kAtLeast, -1.0f, 0.0f};
  const StateCase atleast_cases[] = {{{0, 0, 0, -1}, true}, {{0, 0, 0, -1.1f}, false}};
  check_form("x3 >= -1", atleast, atleast_cases, 2);
}

void test_non_finite_and_latch() {
  ControllerConfig cfg = config_4x1();
  cfg.safe_set.count = 1;  // the firmware's own envelope: |x0| <= 5
  cfg.safe_set.clauses[0].count = 1;
  cfg.safe_set.clauses[0].literals[0] = {0, Relation::kInside, -5.0f, 5.0f};
  static Controller c(cfg);
  const std::size_t size = write(simple_spec(), blob_a);
  c.load(blob_a, size);
  float u = 0.0f;
  const float nan_states[][4] = {{kNaN, 0, 0, 0}, {0, 0, 0, kNaN}, {kInf, 0, 0, 0}, {0, -kInf, 0, 0}};
  std::size_t wrong = 0;
  for (const auto& x : nan_states) {
    const StepStatus s = c.step(x, &u);
    wrong += !(s.fallback == FallbackReason::kNonFiniteState && u == 0.1f && !s.latched);
  }
  harness::check(wrong == 0, "NaN/Inf in any state coordinate: fallback constant part (u = 0.1), no latch");
  const float inside[4] = {1.0f, 0, 0, 0};
  StepStatus s = c.step(inside, &u);
  harness::check(s.used_policy(), "finite state inside the firmware envelope: policy");
  const float outside[4] = {5.5f, 0, 0, 0};
  s = c.step(outside, &u);
  harness::check(s.fallback == FallbackReason::kOutsideSafeSet && s.latched && c.latched() && u == -1.5f,
                 "outside the firmware envelope: fallback (0.1 - 0.5 * 4.5 clamped to -1.5), latch set");
  s = c.step(inside, &u);
  harness::check(s.fallback == FallbackReason::kLatched && s.latched, "back inside: still fallback while latched");
  c.reset_latch();
  s = c.step(inside, &u);
  harness::check(s.used_policy() && !s.latched, "after reset_latch: policy again");
  const safepilco::GateCounters& k = c.counters();
  harness::check(
      k.non_finite_state == 4 && k.outside_safe_set == 1 && k.latched == 1 && k.steps == 8 && k.no_policy == 0,
      "counters: 4 non-finite, 1 outside, 1 latched, 8 steps");

  // An outside-literal holds for NaN (it is "not inside"), so the linear fast path runs the
  // policy on such a state; the non-finite action must still be reported as a non-finite state,
  // also for a coordinate the policy gives zero weight (0 * Inf and 0 * NaN are NaN).
  ControllerConfig outside_cfg = config_4x1();
  outside_cfg.safe_set.count = 1;
  outside_cfg.safe_set.clauses[0].count = 1;
  outside_cfg.safe_set.clauses[0].literals[0] = {2, Relation::kOutside, -0.5f, 0.5f};
  static Controller o(outside_cfg);
  o.load(blob_a, write(simple_spec(), blob_a));
  const float outside_nan_states[][4] = {{0, 0, kNaN, 0}, {0, kInf, 1, 0}, {0, 0, -kInf, 0}};
  wrong = 0;
  for (const auto& x : outside_nan_states) {
    const StepStatus t = o.step(x, &u);
    wrong += !(t.fallback == FallbackReason::kNonFiniteState && u == 0.1f && !t.latched);
  }
  const float safe_state[4] = {1.0f, 0, 1.0f, 0};
  const StepStatus t = o.step(safe_state, &u);
  harness::check(wrong == 0 && !o.latched() && o.counters().non_finite_state == 3 && t.used_policy() &&
                     near(u, 2.0 * std::sin(0.5)),
                 "non-finite state passing an outside-literal: still reported as non-finite state, no latch");

  // A valid policy whose output overflows: W / sigma = 1e9 / 1e-9, times x = 1e21 is Inf, and
  // sin(Inf) = NaN.
  Spec huge = simple_spec();
  huge.weights[0] = 1e9f;
  huge.input_scale[0] = 1e-9f;
  static Controller h(config_4x1());
  h.load(blob_a, write(huge, blob_a));
  const float big[4] = {1e21f, 0, 0, 0};
  s = h.step(big, &u);
  harness::check(s.fallback == FallbackReason::kNonFiniteAction && std::isfinite(u) && u >= -1.5f && u <= 1.5f,
                 "non-finite policy output: fallback, finite bounded action (u = %.3f)", static_cast<double>(u));
}

void test_bounds_and_slew() {
  static Controller c(config_4x1());
  Spec s = simple_spec();
  s.amplitude[0] = 3.0f;  // the policy can exceed the hardware bounds +-1.5
  s.weights[0] = 1.0f;
  std::size_t n = write(s, blob_a);
  c.load(blob_a, n);
  float u;
  const float x[4] = {1.5707964f, 0, 0, 0};
  StepStatus st = c.step(x, &u);
  harness::check(u == 1.5f && (st.adjustments & safepilco::kAdjustClamped) != 0,
                 "policy output 3.0 clamped to hardware bound 1.5");
  s.has_bounds = true, s.action_lo[0] = -0.5f, s.action_hi[0] = 0.75f;
  c.load(blob_a, write(s, blob_a));
  st = c.step(x, &u);
  harness::check(u == 0.75f && (st.adjustments & safepilco::kAdjustClamped) != 0,
                 "blob bounds tighten: clamped to 0.75");
  s.action_lo[0] = -10.0f, s.action_hi[0] = 10.0f;
  c.load(blob_a, write(s, blob_a));
  st = c.step(x, &u);
  harness::check(u == 1.5f, "blob bounds wider than hardware never widen them: 1.5");

  // Slew limit 0.25 per step from a fallback action of 0.1 towards the policy's 1.5.
  static Controller slew(config_4x1());
  s = simple_spec();
  s.amplitude[0] = 3.0f, s.weights[0] = 1.0f;
  s.has_slew = true, s.slew[0] = 0.25f;
  const float nan_state[4] = {kNaN, 0, 0, 0};
  slew.step(nan_state, &u);  // no policy yet: applies 0.1
  slew.load(blob_a, write(s, blob_a));
  const float expected[] = {0.35f, 0.6f, 0.85f, 1.1f, 1.35f, 1.5f, 1.5f};
  std::size_t wrong = 0;
  for (float e : expected) {
    slew.step(x, &u);
    wrong += std::fabs(u - e) > 1e-6f;
  }
  // The policy asks for 3.0 every step, so every step is slew-limited (then clamped at the end).
  harness::check(wrong == 0 && slew.counters().slew_limited == 7,
                 "slew limit 0.25/step ramps 0.1 -> 1.5 in 6 steps (%u limited)",
                 static_cast<unsigned>(slew.counters().slew_limited));

  // The blob's constant fallback replaces the firmware fallback while that blob is active.
  static Controller cf(config_4x1());
  s = simple_spec();
  s.fallback_kind = safepilco::blob::FallbackKind::kConstant, s.fallback[0] = -0.25f;
  cf.load(blob_a, write(s, blob_a));
  st = cf.step(nan_state, &u);
  harness::check(st.fallback == FallbackReason::kNonFiniteState && u == -0.25f,
                 "blob constant fallback used (u = -0.25)");
}

// The general evaluator of the shared constraint language (also used off the device).
void test_safe_set_contains() {
  safepilco::SafeSet set;
  set.count = 2;
  set.clauses[0].count = 2;
  set.clauses[0].literals[0] = {0, Relation::kOutside, -1.0f, 1.0f};
  set.clauses[0].literals[1] = {1, Relation::kAtLeast, 2.0f, 0.0f};
  set.clauses[1].count = 1;
  set.clauses[1].literals[0] = {2, Relation::kAtMost, 0.0f, 5.0f};
  const float inside[3] = {2.0f, 0.0f, 5.0f}, via_second[3] = {0.0f, 2.0f, -1.0f}, neither[3] = {0.5f, 1.0f, 0.0f};
  const float too_hot[3] = {2.0f, 0.0f, 5.5f}, nan_first[3] = {kNaN, 3.0f, 0.0f}, nan_only[3] = {kNaN, 0.0f, 0.0f};
  harness::check(safepilco::safe_set_contains(set, inside, 3) && safepilco::safe_set_contains(set, via_second, 3) &&
                     !safepilco::safe_set_contains(set, neither, 3) && !safepilco::safe_set_contains(set, too_hot, 3),
                 "safe_set_contains: OR inside a clause, AND across clauses");
  harness::check(safepilco::safe_set_contains(set, nan_first, 3) && !safepilco::safe_set_contains(set, nan_only, 3),
                 "safe_set_contains: a NaN coordinate satisfies no literal (even 'outside')");
  harness::check(
      !safepilco::safe_set_contains(set, inside, 2) && safepilco::safe_set_contains(safepilco::SafeSet{}, neither, 3),
      "safe_set_contains: literal beyond state_dim never holds; empty set is everything");
}

void test_no_heap_in_step() {
  static Controller c(config_4x1());
  const Spec s = make_spec(kSizeCases[5], 11u);  // SafeCars 4/1/RBF40
  const std::size_t n = write(s, blob_a);
  Eigen::internal::set_is_malloc_allowed(false);
  const bool loaded = c.load(blob_a, n).ok();
  float u = 0.0f;
  float x[4] = {0.1f, 0.2f, -0.3f, 0.4f};
  bool all_policy = true;
  for (int i = 0; i < 100; ++i) {
    x[0] += 0.01f;
    all_policy &= c.step(x, &u).used_policy();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  harness::check(loaded && all_policy, "load + 100 RBF steps with Eigen heap allocation forbidden");
}

}  // namespace

int main() {
  test_no_policy_and_ab_slots();
  test_install_checks();
  test_constraint_forms();
  test_non_finite_and_latch();
  test_bounds_and_slew();
  test_safe_set_contains();
  test_no_heap_in_step();
  return harness::finish();
}
