// fast_expf / fast_sinf against double-precision exp / sin over dense sampling: every binade
// (stepping through the float bit patterns) and a uniform grid, plus the special values.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "harness.h"
#include "safepilco/fast_math.h"

namespace {

#ifndef SAFEPILCO_FAST_MATH_SAMPLES
#define SAFEPILCO_FAST_MATH_SAMPLES 2000000
#endif
constexpr std::uint32_t kSamples = SAFEPILCO_FAST_MATH_SAMPLES;

// The documented bounds (docs/runtime.md): 1 ulp = 1.19e-7 relative at the top of a binade.
constexpr double kExpMaxRelative = 2.0e-7;
constexpr double kSinMaxAbsolute = 1.5e-7;
constexpr double kSinMaxRelativeSmall = 2.0e-7;  // |x| <= pi/4, no reduction

float from_bits(std::uint32_t b) {
  float f;
  std::memcpy(&f, &b, 4);
  return f;
}
std::uint32_t to_bits(float f) {
  std::uint32_t b;
  std::memcpy(&b, &f, 4);
  return b;
}

// Calls f(x) for kSamples floats evenly spaced in bit pattern over [lo, hi] (both > 0 or
// mirrored for negatives by the caller) and kSamples on a uniform grid.
template <typename F>
void sample(float lo, float hi, F f) {
  const std::uint32_t a = to_bits(lo), b = to_bits(hi);
  const std::uint32_t step = (b - a) / kSamples + 1;
  for (std::uint32_t u = a; u <= b && u >= a; u += step) f(from_bits(u));
  for (std::uint32_t k = 0; k <= kSamples; ++k) f(lo + (hi - lo) * (static_cast<float>(k) / kSamples));
}

void test_exp() {
  double worst = 0.0;
  float worst_x = 0.0f;
  auto measure = [&](float x) {
    const double ref = std::exp(static_cast<double>(x));
    const double err = std::fabs(safepilco::fast_expf(x) - ref) / ref;
    if (err > worst) worst = err, worst_x = x;
  };
  sample(1e-30f, 88.0f, measure);
  sample(1e-30f, 86.0f, [&](float x) { measure(-x); });
  harness::check(worst <= kExpMaxRelative, "fast_expf on [-86, 88]: max relative error %.3g at x = %.9g (limit %.1e)", worst,
                 static_cast<double>(worst_x), kExpMaxRelative);
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  harness::check(safepilco::fast_expf(0.0f) == 1.0f && safepilco::fast_expf(-0.0f) == 1.0f, "fast_expf(+-0) == 1");
  harness::check(safepilco::fast_expf(-86.5f) == 0.0f && safepilco::fast_expf(-1e30f) == 0.0f && safepilco::fast_expf(-inf) == 0.0f,
                 "fast_expf below -86 and of -Inf is 0");
  harness::check(safepilco::fast_expf(88.5f) == inf && safepilco::fast_expf(inf) == inf, "fast_expf above 88 and of +Inf is +Inf");
  harness::check(std::isnan(safepilco::fast_expf(nan)), "fast_expf(NaN) is NaN");
}

void test_sin() {
  double worst = 0.0, worst_rel = 0.0;
  float worst_x = 0.0f, worst_rel_x = 0.0f;
  auto measure = [&](float x) {
    const double ref = std::sin(static_cast<double>(x));
    const double err = std::fabs(safepilco::fast_sinf(x) - ref);
    if (err > worst) worst = err, worst_x = x;
    if (std::fabs(x) <= 0.7853981f && ref != 0.0 && err / std::fabs(ref) > worst_rel) worst_rel = err / std::fabs(ref), worst_rel_x = x;
  };
  sample(1e-30f, 6433.0f, measure);
  sample(1e-30f, 6433.0f, [&](float x) { measure(-x); });
  harness::check(worst <= kSinMaxAbsolute, "fast_sinf on |x| <= 6433: max absolute error %.3g at x = %.9g (limit %.1e)", worst,
                 static_cast<double>(worst_x), kSinMaxAbsolute);
  harness::check(worst_rel <= kSinMaxRelativeSmall, "fast_sinf on |x| <= pi/4: max relative error %.3g at x = %.9g (limit %.1e)",
                 worst_rel, static_cast<double>(worst_rel_x), kSinMaxRelativeSmall);
  bool bounded = true;
  sample(6433.0f, 3.4e38f, [&](float x) {
    const float s = safepilco::fast_sinf(x), t = safepilco::fast_sinf(-x);
    bounded &= s >= -1.0f && s <= 1.0f && t >= -1.0f && t <= 1.0f;
  });
  harness::check(bounded, "fast_sinf of every sampled |x| in [6433, 3.4e38] is in [-1, 1]");
  const float inf = std::numeric_limits<float>::infinity();
  harness::check(std::isnan(safepilco::fast_sinf(inf)) && std::isnan(safepilco::fast_sinf(-inf)) &&
                     std::isnan(safepilco::fast_sinf(std::numeric_limits<float>::quiet_NaN())),
                 "fast_sinf of NaN and +-Inf is NaN");
  harness::check(safepilco::fast_sinf(0.0f) == 0.0f, "fast_sinf(0) == 0");
}

}  // namespace

int main() {
  test_exp();
  test_sin();
  return harness::finish();
}
