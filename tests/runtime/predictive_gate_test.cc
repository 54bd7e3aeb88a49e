// The predictive safety gate (docs/runtime.md, "Predictive gate"), on the host and on both
// boards: the float32 one-step prediction against a double-precision evaluation of the same
// model, the probability of leaving the safe set against closed-form normal masses for each
// literal form and the inclusion-exclusion over clauses, and the Controller with the gate off, in
// fallback and in shrink mode (reason codes, adjustments, counters), with v1 blobs unchanged.
#include <cmath>
#include <cstring>
#include <new>

#include "harness.h"
#include "independent_writer.h"
#include "rng.h"
#include "safepilco/controller.h"
#include "safepilco/predictive_gate.h"
#include "spec.h"

using safepilco::Controller;
using safepilco::ControllerConfig;
using safepilco::FallbackReason;
using safepilco::PredictiveGate;
using safepilco::Relation;
using safepilco::StepStatus;

namespace {

ModelSpec model_spec;                   // large: static
safepilco::GateModel loaded_models[2];  // the firmware's storage for the A/B slots
safepilco::GateModel& probe = loaded_models[0];
std::uint8_t blob[34 * 1024];  // the largest case: Swimmer-sized policy (8/2/40) with M = 40

double phi(double t) { return 0.5 * std::erfc(-t / std::sqrt(2.0)); }

// The documented formulas in double on the float32 values (docs/blob-format.md).
void reference_predict(const ModelSpec& m, std::size_t D, std::size_t U, const float* x, const float* u, double* mean,
                       double* variance) {
  const std::size_t F = D + U, M = m.M, P = M * (M + 1) / 2;
  double z[safepilco::kMaxGateInputs], k[safepilco::kMaxGatePoints];
  for (std::size_t f = 0; f < F; ++f) z[f] = (double{f < D ? x[f] : u[f - D]} - m.input_mean[f]) / m.input_scale[f];
  for (std::size_t a = 0; a < D; ++a) {
    double mk = 0.0, quad = 0.0;
    for (std::size_t i = 0; i < M; ++i) {
      double t = 0.0;
      for (std::size_t f = 0; f < F; ++f) {
        const double d = (z[f] - m.inducing[i * F + f]) / m.lengthscales[a * F + f];
        t += d * d;
      }
      k[i] = m.signal_variance[a] * std::exp(-0.5 * t);
      mk += m.beta[a * M + i] * k[i];
    }
    // |G' k|^2, G packed by columns: column j (rows j..M-1) starts at j M - j (j - 1) / 2.
    for (std::size_t j = 0; j < M; ++j) {
      double y = 0.0;
      for (std::size_t i = j; i < M; ++i) y += m.variance_factor[a * P + j * M - j * (j - 1) / 2 + (i - j)] * k[i];
      quad += y * y;
    }
    const double latent = std::fmax(0.0, m.signal_variance[a] - quad);
    mean[a] = x[a] + m.target_mean[a] + double{m.target_scale[a]} * mk;
    variance[a] = double{m.target_scale[a]} * m.target_scale[a] * (latent + m.noise_variance[a]);
  }
}

// A plausible random model per size (SafeCars 4/1, Swimmer 8/2) and M = 10, 20, 40: float32
// prediction within 2e-5 (mean, relative to the target scale) and 1e-3 relative (variance) of
// the double evaluation. The random factor is not a FITC fit's; make_model_spec keeps it small, so
// that the latent variance is mostly positive, as a fitted model's is.
void test_prediction() {
  const std::size_t sizes[][2] = {{4, 1}, {8, 2}};
  for (const auto& size : sizes) {
    for (std::size_t M : {10u, 20u, 40u}) {
      if (M > safepilco::kMaxGatePoints) continue;
      const std::size_t D = size[0], U = size[1];
      make_model_spec(model_spec, D, U, M, static_cast<std::uint32_t>(17 * M + D));
      Spec s = make_spec(kSizeCases[D == 4 ? 5 : 4], 5u);
      s.model = &model_spec;
      const std::size_t n = independent_writer::write(s, blob, sizeof blob);
      safepilco::LoadedBlob* loaded = nullptr;
      static safepilco::LoadedBlob storage;
      loaded = &storage;
      if (!harness::check(n > 0 && safepilco::load_blob(blob, n, loaded, &probe).ok() && probe.present(),
                          "D=%u U=%u M=%u: v2 blob loads", unsigned(D), unsigned(U), unsigned(M)))
        continue;
      Rng rng(static_cast<std::uint32_t>(M));
      double worst_mean = 0.0, worst_var = 0.0;
      for (int trial = 0; trial < 200; ++trial) {
        float x[safepilco::kMaxStateDim], u[safepilco::kMaxActionDim];
        for (std::size_t d = 0; d < D; ++d)
          x[d] = static_cast<float>(model_spec.input_mean[d] + model_spec.input_scale[d] * rng.normal());
        for (std::size_t a = 0; a < U; ++a)
          u[a] = static_cast<float>(model_spec.input_mean[D + a] + model_spec.input_scale[D + a] * rng.normal());
        float mean[safepilco::kMaxStateDim], var[safepilco::kMaxStateDim];
        double rm[safepilco::kMaxStateDim], rv[safepilco::kMaxStateDim];
        safepilco::predict_next_state(probe, x, u, mean, var);
        reference_predict(model_spec, D, U, x, u, rm, rv);
        for (std::size_t d = 0; d < D; ++d) {
          const double scale = model_spec.target_scale[d] + std::fabs(x[d]) * 1e-2;
          worst_mean = std::fmax(worst_mean, std::fabs(mean[d] - rm[d]) / scale);
          worst_var = std::fmax(worst_var, std::fabs(var[d] - rv[d]) / rv[d]);
        }
      }
      harness::check(worst_mean <= 2e-5 && worst_var <= 1e-3,
                     "D=%u U=%u M=%u: float32 prediction vs double: mean %.2g (of the target scale), variance %.2g "
                     "relative (limits 2e-5, 1e-3)",
                     unsigned(D), unsigned(U), unsigned(M), worst_mean, worst_var);
    }
  }
}

safepilco::Literal lit(std::uint8_t dim, Relation r, float lo, float hi) { return {dim, r, lo, hi}; }

// Closed forms in double for each literal form and for the paper's three constraint shapes.
void test_probability() {
  const float mean[3] = {0.3f, -0.2f, 1.1f}, var[3] = {0.04f, 0.25f, 0.09f};
  const double sd[3] = {0.2, 0.5, 0.3};
  auto in = [&](int d, double lo, double hi) { return phi((hi - mean[d]) / sd[d]) - phi((lo - mean[d]) / sd[d]); };
  struct Case {
    const char* what;
    safepilco::SafeSet set;
    double expected;
  } cases[4];
  safepilco::SafeSet s;
  s.count = 1, s.clauses[0].count = 1, s.clauses[0].literals[0] = lit(0, Relation::kInside, -0.1f, 0.5f);
  cases[0] = {"inside literal", s, 1.0 - in(0, -0.1, 0.5)};
  s.clauses[0].literals[0] = lit(2, Relation::kAtMost, 0.0f, 1.3f);
  cases[1] = {"at-most literal", s, 1.0 - phi((1.3 - 1.1) / 0.3)};
  // Cars: x0 outside [-0.2, 0.4] OR x2 outside [0.9, 1.4]: fails when both are inside.
  s.clauses[0].count = 2;
  s.clauses[0].literals[0] = lit(0, Relation::kOutside, -0.2f, 0.4f);
  s.clauses[0].literals[1] = lit(2, Relation::kOutside, 0.9f, 1.4f);
  cases[2] = {"one clause of two outside literals", s, in(0, -0.2, 0.4) * in(2, 0.9, 1.4)};
  // Two clauses on two dims (|th1| < a AND th2 >= b) and a third on dim 0 again (x0 <= 0.6):
  // 1 - P(x0 in [-0.5, 0.5] and x0 <= 0.6) P(x1 >= -0.8).
  safepilco::SafeSet t;
  t.count = 3;
  t.clauses[0].count = 1, t.clauses[0].literals[0] = lit(0, Relation::kInside, -0.5f, 0.5f);
  t.clauses[1].count = 1, t.clauses[1].literals[0] = lit(1, Relation::kAtLeast, -0.8f, 0.0f);
  t.clauses[2].count = 1, t.clauses[2].literals[0] = lit(0, Relation::kAtMost, 0.0f, 0.6f);
  cases[3] = {"three clauses, two on one dim", t, 1.0 - in(0, -0.5, 0.5) * (1.0 - phi((-0.8 + 0.2) / 0.5))};
  for (const Case& c : cases) {
    const float p = safepilco::probability_outside(c.set, mean, var, 3);
    harness::check(std::fabs(p - c.expected) <= 2e-6, "P(outside), %s: %.7f (expected %.7f)", c.what,
                   static_cast<double>(p), c.expected);
  }
  safepilco::SafeSet empty;
  harness::check(safepilco::probability_outside(empty, mean, var, 3) == 0.0f, "P(outside) of no constraint is 0");
}

// D = 1, U = 1: x_{t+1} = x + 0.04 * 5 exp(-1/2 ((u - 1) / 0.3)^2) (+ noise), safe set x <= 0.5,
// epsilon 0.05; the policy's action is 1 everywhere (2 sin(pi / 6)), the fallback's 0. At x = 0.4
// the action 1 predicts 0.6 (risk ~1), 0.5 a risk ~0.1, 0.25 a risk ~0.01: shrink halves twice.
Spec drift_spec(bool with_model) {
  Spec s;
  s.D = 1, s.U = 1;
  s.input_scale[0] = 1.0f;
  s.amplitude[0] = 2.0f;
  s.bias[0] = 0.5235987756f;
  std::strcpy(s.task, "predictive");
  s.safe_set.count = 1;
  s.safe_set.clauses[0].count = 1;
  s.safe_set.clauses[0].literals[0] = lit(0, Relation::kAtMost, 0.0f, 0.5f);
  s.threshold = 0.05f;
  if (with_model) {
    ModelSpec& m = model_spec;
    m = ModelSpec{};
    m.M = 1;
    m.input_scale[0] = m.input_scale[1] = 1.0f;
    m.target_scale[0] = 0.04f;
    m.inducing[1] = 1.0f;
    m.lengthscales[0] = 1000.0f, m.lengthscales[1] = 0.3f;
    m.signal_variance[0] = 1.0f;
    m.noise_variance[0] = 1e-4f;
    m.beta[0] = 5.0f;
    m.variance_factor[0] = 1.0f;  // iK = 1
    s.model = &m;
  }
  return s;
}

ControllerConfig drift_config(PredictiveGate mode, std::uint8_t halvings = 4) {
  ControllerConfig c;
  c.state_dim = 1, c.action_dim = 1;
  c.action_lo[0] = -2.0f, c.action_hi[0] = 2.0f;
  c.predictive = mode;
  c.max_halvings = halvings;
  c.gate_models = loaded_models;
  c.predictive_step = safepilco::predictive_gate_step;
  return c;
}

// One Controller (11.8 KB) at a time in one static buffer: the netduinoplus2 image's RAM is small.
alignas(Controller) unsigned char controller_storage[sizeof(Controller)];
Controller* current = nullptr;
Controller& fresh(const ControllerConfig& config) {
  if (current != nullptr) current->~Controller();
  current = new (controller_storage) Controller(config);
  return *current;
}

void test_controller() {
  const std::size_t n2 = independent_writer::write(drift_spec(true), blob, sizeof blob);
  const float near_edge[1] = {0.4f}, far[1] = {-1.0f};
  float u = 0.0f;
  {
    Controller& c = fresh(drift_config(PredictiveGate::kOff));
    harness::check(c.load(blob, n2).ok(), "gate off: v2 blob installs");
    const StepStatus s = c.step(near_edge, &u);
    harness::check(s.used_policy() && std::fabs(u - 1.0f) < 1e-5f && c.counters().predictive_checks == 0 &&
                       std::isnan(c.step_risk(0)),
                   "gate off: the policy's action 1 runs unjudged (u = %.6f)", static_cast<double>(u));
  }
  {
    Controller& c = fresh(drift_config(PredictiveGate::kFallback));
    harness::check(c.load(blob, n2).ok(), "fallback mode: v2 blob installs");
    StepStatus s = c.step(near_edge, &u);
    harness::check(s.fallback == FallbackReason::kPredictedUnsafe && u == 0.0f && !s.latched && !c.latched() &&
                       c.counters().predicted_unsafe == 1 && c.counters().predictive_checks == 1 &&
                       c.step_risk(0) > 0.05f && std::isnan(c.step_risk(1)),
                   "fallback mode at x = 0.4: predicted unsafe, fallback 0 applied, not latched (u = %.6f)",
                   static_cast<double>(u));
    s = c.step(far, &u);
    harness::check(s.used_policy() && std::fabs(u - 1.0f) < 1e-5f && c.counters().predictive_checks == 2 &&
                       c.counters().predicted_unsafe == 1 && c.step_risk(1) <= 0.05f,
                   "fallback mode at x = -1: predicted safe, the policy runs");
  }
  {
    Controller& c = fresh(drift_config(PredictiveGate::kShrink));
    harness::check(c.load(blob, n2).ok(), "shrink mode: v2 blob installs");
    const StepStatus s = c.step(near_edge, &u);
    harness::check(s.used_policy() && (s.adjustments & safepilco::kAdjustShrunk) != 0 && std::fabs(u - 0.25f) < 1e-5f &&
                       c.counters().shrunk == 1 && c.counters().predicted_unsafe == 0,
                   "shrink mode at x = 0.4: two halvings to u = 0.25 (u = %.6f)", static_cast<double>(u));
  }
  {
    Controller& c = fresh(drift_config(PredictiveGate::kShrink, 1));
    harness::check(c.load(blob, n2).ok(), "shrink mode, 1 halving: v2 blob installs");
    const StepStatus s = c.step(near_edge, &u);
    harness::check(s.fallback == FallbackReason::kPredictedUnsafe && u == 0.0f && c.counters().shrunk == 0 &&
                       c.counters().predicted_unsafe == 1,
                   "shrink mode with 1 halving: u = 0.5 still unsafe, fallback (u = %.6f)", static_cast<double>(u));
  }
  {
    // A v1 blob under an enabled gate behaves exactly as without it.
    const std::size_t n1 = independent_writer::write(drift_spec(false), blob, sizeof blob);
    Controller& c = fresh(drift_config(PredictiveGate::kFallback));
    harness::check(c.load(blob, n1).ok(), "fallback mode: v1 blob installs");
    const StepStatus s = c.step(near_edge, &u);
    harness::check(s.used_policy() && s.adjustments == 0 && std::fabs(u - 1.0f) < 1e-5f &&
                       c.counters().predictive_checks == 0 && std::isnan(c.step_risk(0)),
                   "fallback mode, v1 blob: the policy runs as today, unjudged");
  }
  ControllerConfig bad = drift_config(PredictiveGate::kFallback);
  bad.gate_models = nullptr;
  harness::check(safepilco::validate(bad) == safepilco::ConfigError::kBadPredictive,
                 "config: predictive gate without model storage refused");
  bad = drift_config(PredictiveGate::kShrink, 0);
  harness::check(safepilco::validate(bad) == safepilco::ConfigError::kBadPredictive, "config: 0 halvings refused");
  bad = drift_config(PredictiveGate::kFallback);
  bad.predictive_step = nullptr;
  harness::check(safepilco::validate(bad) == safepilco::ConfigError::kBadPredictive,
                 "config: predictive gate without its risk function refused");
  bad = drift_config(PredictiveGate::kOff);
  bad.gate_models = nullptr;
  harness::check(safepilco::validate(bad) == safepilco::ConfigError::kOk, "config: gate off needs no storage");
}

}  // namespace

int main() {
  test_prediction();
  test_probability();
  test_controller();
  return harness::finish();
}
