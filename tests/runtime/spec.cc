#include "spec.h"

#include <cmath>
#include <cstring>

#include "rng.h"

Spec make_spec(const SizeCase& size, std::uint32_t seed) {
  Rng rng(seed);
  Spec s;
  s.D = size.state;
  s.U = size.action;
  s.N = size.basis;
  std::strncpy(s.task, size.task, sizeof s.task - 1);
  s.seed = seed;
  // The linear case is BAS-like: temperatures around 20 degC, so the folded offset b - W' mu
  // involves cancellation, as it will on the plant.
  const double offset = size.basis == 0 ? 20.0 : 0.0;
  for (std::size_t d = 0; d < s.D; ++d) {
    s.input_mean[d] = static_cast<float>(offset + rng.normal());
    s.input_scale[d] = static_cast<float>(rng.uniform(0.5, 3.0));
  }
  for (std::size_t a = 0; a < s.U; ++a) {
    s.amplitude[a] = static_cast<float>(rng.uniform(0.5, 10.0));
    s.bias[a] = static_cast<float>(0.3 * rng.normal());
  }
  if (s.linear()) {
    for (std::size_t i = 0; i < s.U * s.D; ++i) s.weights[i] = static_cast<float>(0.5 * rng.normal());
    return s;
  }
  for (std::size_t i = 0; i < s.N * s.D; ++i) s.centres[i] = static_cast<float>(rng.normal());
  for (std::size_t i = 0; i < s.U * s.D; ++i) s.lengthscales[i] = static_cast<float>(rng.uniform(0.3, 3.0));
  for (std::size_t i = 0; i < s.U * s.N; ++i) s.weights[i] = static_cast<float>(rng.normal());
  return s;
}

void make_model_spec(ModelSpec& m, std::size_t D, std::size_t U, std::size_t M, std::uint32_t seed) {
  Rng rng(seed);
  const std::size_t F = D + U, E = D, P = safepilco::blob::model_packed_size(M);
  m.M = M;
  for (std::size_t f = 0; f < F; ++f) {
    m.input_mean[f] = static_cast<float>(rng.normal());
    m.input_scale[f] = static_cast<float>(rng.uniform(0.5, 3.0));
  }
  for (std::size_t a = 0; a < E; ++a) {
    m.target_mean[a] = static_cast<float>(0.1 * rng.normal());
    m.target_scale[a] = static_cast<float>(rng.uniform(0.1, 2.0));
    m.signal_variance[a] = static_cast<float>(rng.uniform(0.5, 2.0));
    m.noise_variance[a] = static_cast<float>(rng.uniform(1e-4, 1e-2));
  }
  for (std::size_t i = 0; i < M * F; ++i) m.inducing[i] = static_cast<float>(rng.normal());
  for (std::size_t i = 0; i < E * F; ++i) m.lengthscales[i] = static_cast<float>(rng.uniform(0.5, 3.0));
  for (std::size_t i = 0; i < E * M; ++i) m.beta[i] = static_cast<float>(rng.normal());
  for (std::size_t a = 0; a < E; ++a) {
    for (std::size_t j = 0, k = 0; j < M; ++j) {  // packed by columns, the diagonal first
      for (std::size_t i = j; i < M; ++i, ++k) {
        // Small enough that |G' k|^2 stays mostly below sf2, as a fitted model's does.
        m.variance_factor[a * P + k] = static_cast<float>(i == j ? rng.uniform(0.05, 0.25) : 0.01 * rng.normal());
      }
    }
  }
}

safepilco::BlobContents contents_of(const Spec& s) {
  safepilco::BlobContents c;
  c.policy = safepilco::describe_policy(s, static_cast<std::uint8_t>(s.D), static_cast<std::uint8_t>(s.U),
                                        static_cast<std::uint16_t>(s.N));
  safepilco::GateDescription& g = c.gate;
  g.fallback_kind = s.fallback_kind;
  g.fallback_action = s.fallback_kind == safepilco::blob::FallbackKind::kConstant ? s.fallback : nullptr;
  g.action_lo = s.has_bounds ? s.action_lo : nullptr;
  g.action_hi = s.has_bounds ? s.action_hi : nullptr;
  g.slew_limit = s.has_slew ? s.slew : nullptr;
  g.safe_set = s.safe_set;
  c.metadata.task_name = s.task;
  c.metadata.trainer_version = s.trainer;
  c.metadata.seed = s.seed;
  c.metadata.predicted_risk = s.risk;
  c.metadata.risk_threshold = s.threshold;
  c.metadata.export_forced = s.forced;
  if (s.model != nullptr) c.model = safepilco::describe_model(*s.model, static_cast<std::uint16_t>(s.model->M));
  return c;
}

void reference_action(const Spec& s, const float* state, double* action) {
  double xn[safepilco::kMaxStateDim];
  for (std::size_t d = 0; d < s.D; ++d) xn[d] = (double{state[d]} - s.input_mean[d]) / s.input_scale[d];
  for (std::size_t a = 0; a < s.U; ++a) {
    double pre = 0.0;
    if (s.linear()) {
      pre = s.bias[a];
      for (std::size_t d = 0; d < s.D; ++d) pre += double{s.weights[a * s.D + d]} * xn[d];
    } else {
      for (std::size_t i = 0; i < s.N; ++i) {
        double maha = 0.0;
        for (std::size_t d = 0; d < s.D; ++d) {
          const double t = (xn[d] - s.centres[i * s.D + d]) / s.lengthscales[a * s.D + d];
          maha += t * t;
        }
        pre += double{s.weights[a * s.N + i]} * std::exp(-0.5 * maha);
      }
    }
    action[a] = s.amplitude[a] * std::sin(pre);
  }
}
