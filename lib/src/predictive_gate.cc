#include "safepilco/predictive_gate.h"

#include "safepilco/fast_math.h"

namespace safepilco {
namespace {

constexpr float kInf = __builtin_inff();

// A union of disjoint intervals, sorted. Intersecting with a literal's failing set adds at most
// one interval (an inside literal fails on two half-lines around one gap, and only the one
// interval that contains the gap splits), so the count stays at most 1 + the literals.
constexpr std::size_t kMaxIntervals = kMaxClauses * kMaxLiteralsPerClause + 1;
struct Region {
  float lo[kMaxIntervals];
  float hi[kMaxIntervals];
  std::size_t count;
};

// Clips every interval to [a, b], dropping the empty ones (in place).
void clip(Region& r, float a, float b) {
  std::size_t w = 0;
  for (std::size_t i = 0; i < r.count; ++i) {
    const float lo = r.lo[i] > a ? r.lo[i] : a, hi = r.hi[i] < b ? r.hi[i] : b;
    if (lo < hi) r.lo[w] = lo, r.hi[w] = hi, ++w;
  }
  r.count = w;
}

// Removes the gap [a, b] (a <= b) from every interval (in place; at most one interval splits).
void remove_gap(Region& r, float a, float b) {
  std::size_t w = 0;
  for (std::size_t i = 0; i < r.count; ++i) {
    const float lo = r.lo[i], hi = r.hi[i];
    if (lo < a && hi > b) {                  // splits; every later interval lies above b and stays as it is
      if (r.count >= kMaxIntervals) return;  // cannot happen (see kMaxIntervals)
      const std::size_t tail = r.count - i - 1;
      for (std::size_t k = tail; k-- > 0;) r.lo[w + 2 + k] = r.lo[i + 1 + k], r.hi[w + 2 + k] = r.hi[i + 1 + k];
      r.lo[w] = lo, r.hi[w] = a, r.lo[w + 1] = b, r.hi[w + 1] = hi;
      r.count = w + 2 + tail;
      return;
    }
    const float left_hi = hi < a ? hi : a;  // the part below the gap, or above it
    if (lo < left_hi) {
      r.lo[w] = lo, r.hi[w] = left_hi, ++w;
    } else {
      const float right_lo = lo > b ? lo : b;
      if (right_lo < hi) r.lo[w] = right_lo, r.hi[w] = hi, ++w;
    }
  }
  r.count = w;
}

// region := region intersected with the set where the literal fails (boundaries have
// probability 0 under a Gaussian, so open and closed ends are the same here).
void intersect(Region& region, const Literal& l) {
  switch (l.relation) {
    case Relation::kInside: remove_gap(region, l.lo, l.hi); return;
    case Relation::kOutside: clip(region, l.lo, l.hi); return;
    case Relation::kAtMost: clip(region, l.hi, kInf); return;
    case Relation::kAtLeast: clip(region, -kInf, l.lo); return;
  }
}

// Gaussian mass of the region for x ~ N(m, v).
float mass(const Region& region, float m, float v) {
  const float inv_sd = 1.0f / __builtin_sqrtf(v);
  float p = 0.0f;
  for (std::size_t i = 0; i < region.count; ++i) {
    const float a = region.lo[i] == -kInf ? 0.0f : fast_normal_cdf((region.lo[i] - m) * inv_sd);
    const float b = region.hi[i] == kInf ? 1.0f : fast_normal_cdf((region.hi[i] - m) * inv_sd);
    p += b - a;
  }
  return p;
}

}  // namespace

void predict_next_state(const GateModel& model, const float* x, const float* u, float* mean, float* variance) {
  const std::size_t F = model.input_dim, E = model.output_dim, M = model.point_count;
  const std::size_t P = blob::model_packed_size(M);
  float z[kMaxGateInputs];
  for (std::size_t f = 0; f < F; ++f) z[f] = ((f < E ? x[f] : u[f - E]) - model.input_mean[f]) / model.input_scale[f];
  float k[kMaxGatePoints];
  // exp(-1/2 t^2) = 2^(-(t sqrt(log2(e) / 2))^2): the RBF policy's kernel trick (policy.h).
  constexpr float kHalfLog2eSqrt = 8.493217826e-01f;
  for (std::size_t a = 0; a < E; ++a) {
    float s[kMaxGateInputs];
    for (std::size_t f = 0; f < F; ++f) s[f] = kHalfLog2eSqrt / model.lengthscales[a * F + f];
    const float sf2 = model.signal_variance[a];
    const float* beta = model.beta + a * M;
    float mk = 0.0f;
    for (std::size_t i = 0; i < M; ++i) {
      const float* zi = model.inducing + i * F;
      float t = 0.0f;
      for (std::size_t f = 0; f < F; ++f) {
        const float d = (z[f] - zi[f]) * s[f];
        t += d * d;
      }
      k[i] = sf2 * fast_exp2_nonpositive(-t);
      mk += beta[i] * k[i];
    }
    // k' iK k = |G' k|^2: (G' k)_j is column j of G (rows j..M-1, stored contiguously) dot k.
    const float* column = model.variance_factor + a * P;
    float quad = 0.0f;
    for (std::size_t j = 0; j < M; ++j) {
      float y = 0.0f;
      for (std::size_t i = j; i < M; ++i) y += column[i - j] * k[i];
      quad += y * y;
      column += M - j;
    }
    const float latent = sf2 - quad;
    const float scale = model.target_scale[a];
    mean[a] = x[a] + model.target_mean[a] + scale * mk;
    variance[a] = scale * scale * ((latent > 0.0f ? latent : 0.0f) + model.noise_variance[a]);
  }
}

float probability_outside(const SafeSet& set, const float* mean, const float* variance, std::size_t state_dim) {
  const std::size_t C = set.count;
  // P(some clause fails) = sum over non-empty subsets S of (-1)^(|S|+1) P(every clause of S fails);
  // with independent coordinates each term is a product over dims of the mass of the
  // intersection of the failing sets of S's literals on that dim.
  float total = 0.0f;
  for (std::uint32_t subset = 1; subset < (1u << C); ++subset) {
    float term = 1.0f;
    int size = 0;
    for (std::size_t d = 0; d < state_dim && term > 0.0f; ++d) {
      Region region;
      region.lo[0] = -kInf, region.hi[0] = kInf, region.count = 1;
      bool constrained = false;
      for (std::size_t c = 0; c < C; ++c) {
        if ((subset & (1u << c)) == 0) continue;
        for (std::size_t l = 0; l < set.clauses[c].count; ++l) {
          if (set.clauses[c].literals[l].dim != d) continue;
          intersect(region, set.clauses[c].literals[l]);
          constrained = true;
        }
      }
      if (constrained) term *= mass(region, mean[d], variance[d]);
    }
    for (std::size_t c = 0; c < C; ++c) size += (subset >> c) & 1u;
    total += (size & 1) ? term : -term;
  }
  return total < 0.0f ? 0.0f : (total > 1.0f ? 1.0f : total);
}

float predicted_risk(const GateModel& model, const SafeSet& set, const float* state, const float* action) {
  float mean[kMaxStateDim], variance[kMaxStateDim];
  predict_next_state(model, state, action, mean, variance);
  return probability_outside(set, mean, variance, model.output_dim);
}

StepStatus predictive_gate_step(Controller& c, StepStatus status, const LoadedBlob& blob, const GateModel& model,
                                const float* lo, const float* hi, const float* state, float* action) {
  const std::size_t U = c.config_.action_dim;
  const auto safe = [&](const float* u) {
    return predicted_risk(model, blob.gate.safe_set, state, u) <= blob.metadata.risk_threshold;
  };
  ++c.counters_.predictive_checks;
  c.last_predicted_risk_ = predicted_risk(model, blob.gate.safe_set, state, action);
  if (c.last_predicted_risk_ <= blob.metadata.risk_threshold) return status;
  float fallback[kMaxActionDim];
  c.run_fallback(&blob, state, true, fallback);
  for (std::size_t a = 0; a < U; ++a)
    fallback[a] = fallback[a] < lo[a] ? lo[a] : (fallback[a] > hi[a] ? hi[a] : fallback[a]);
  if (c.config_.predictive == PredictiveGate::kShrink) {
    for (std::size_t k = 0; k < c.config_.max_halvings; ++k) {
      for (std::size_t a = 0; a < U; ++a) action[a] = fallback[a] + 0.5f * (action[a] - fallback[a]);
      if (safe(action)) {
        status.adjustments |= kAdjustShrunk;
        ++c.counters_.shrunk;
        return status;
      }
    }
  }
  for (std::size_t a = 0; a < U; ++a) action[a] = fallback[a];
  status.fallback = FallbackReason::kPredictedUnsafe;
  ++c.counters_.predicted_unsafe;
  return status;
}

}  // namespace safepilco
