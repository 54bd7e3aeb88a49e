// fast_expf / fast_sinf / fast_erff against double-precision exp / sin / erf over dense sampling: every binade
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
constexpr double kErfMaxAbsolute = 4.0e-7;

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
  harness::check(worst <= kExpMaxRelative, "fast_expf on [-86, 88]: max relative error %.3g at x = %.9g (limit %.1e)",
                 worst, static_cast<double>(worst_x), kExpMaxRelative);
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  harness::check(safepilco::fast_expf(0.0f) == 1.0f && safepilco::fast_expf(-0.0f) == 1.0f, "fast_expf(+-0) == 1");
  harness::check(safepilco::fast_expf(-86.5f) == 0.0f && safepilco::fast_expf(-1e30f) == 0.0f &&
                     safepilco::fast_expf(-inf) == 0.0f,
                 "fast_expf below -86 and of -Inf is 0");
  harness::check(safepilco::fast_expf(88.5f) == inf && safepilco::fast_expf(inf) == inf,
                 "fast_expf above 88 and of +Inf is +Inf");
  harness::check(std::isnan(safepilco::fast_expf(nan)), "fast_expf(NaN) is NaN");
}

void test_exp2_nonpositive() {
  double worst = 0.0;
  float worst_t = 0.0f;
  auto measure = [&](float t) {
    const double ref = std::exp2(static_cast<double>(t));
    const double err = std::fabs(safepilco::fast_exp2_nonpositive(t) - ref) / ref;
    if (err > worst) worst = err, worst_t = t;
  };
  sample(1e-30f, 125.0f, [&](float t) { measure(-t); });
  measure(0.0f);
  harness::check(worst <= kExpMaxRelative,
                 "fast_exp2_nonpositive on [-125, 0]: max relative error %.3g at t = %.9g (limit %.1e)", worst,
                 static_cast<double>(worst_t), kExpMaxRelative);
  const float floor = std::ldexp(1.0f, -125);
  harness::check(safepilco::fast_exp2_nonpositive(-200.0f) == floor &&
                     safepilco::fast_exp2_nonpositive(-std::numeric_limits<float>::infinity()) == floor,
                 "fast_exp2_nonpositive below -125 and of -Inf is 2^-125");
}

void test_sin() {
  double worst = 0.0, worst_rel = 0.0;
  float worst_x = 0.0f, worst_rel_x = 0.0f;
  bool bounded_accurate = true;  // no clamp below 6433: fast_math.h proves |y| <= 1 there
  auto measure = [&](float x) {
    const double ref = std::sin(static_cast<double>(x));
    const float y = safepilco::fast_sinf(x);
    bounded_accurate &= y <= 1.0f && y >= -1.0f;
    const double err = std::fabs(y - ref);
    if (err > worst) worst = err, worst_x = x;
    if (std::fabs(x) <= 0.7853981f && ref != 0.0 && err / std::fabs(ref) > worst_rel)
      worst_rel = err / std::fabs(ref), worst_rel_x = x;
  };
  sample(1e-30f, 6433.0f, measure);
  sample(1e-30f, 6433.0f, [&](float x) { measure(-x); });
  harness::check(worst <= kSinMaxAbsolute, "fast_sinf on |x| <= 6433: max absolute error %.3g at x = %.9g (limit %.1e)",
                 worst, static_cast<double>(worst_x), kSinMaxAbsolute);
  harness::check(worst_rel <= kSinMaxRelativeSmall,
                 "fast_sinf on |x| <= pi/4: max relative error %.3g at x = %.9g (limit %.1e)", worst_rel,
                 static_cast<double>(worst_rel_x), kSinMaxRelativeSmall);
  // Where the cosine kernel is near 1: every multiple of pi/2 up to 6433 and 4 ulps either side.
  for (int n = 0; n <= 4095; ++n) {
    float x = static_cast<float>(n * 1.5707963267948966);
    for (int k = 0; k < 4; ++k) x = std::nextafter(x, 0.0f);
    for (int k = 0; k < 9; ++k, x = std::nextafter(x, 7000.0f)) {
      const float y = safepilco::fast_sinf(x), z = safepilco::fast_sinf(-x);
      bounded_accurate &= y <= 1.0f && y >= -1.0f && z <= 1.0f && z >= -1.0f;
    }
  }
  harness::check(bounded_accurate,
                 "fast_sinf on |x| <= 6433 (unclamped) is in [-1, 1], also next to every multiple of pi/2");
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

// fast_erff over every binade of (1e-30, 3.4e38) and its mirror, and fast_normal_cdf on a grid.
void test_erf() {
  double worst = 0.0;
  float worst_x = 0.0f;
  bool odd = true;
  auto measure = [&](float x) {
    const double err = std::fabs(safepilco::fast_erff(x) - std::erf(static_cast<double>(x)));
    if (err > worst) worst = err, worst_x = x;
    odd &= safepilco::fast_erff(-x) == -safepilco::fast_erff(x);
  };
  sample(1e-30f, 3.4e38f, measure);
  sample(1e-30f, 6.0f, measure);  // densely where erf is not yet 1 in float
  harness::check(worst <= kErfMaxAbsolute && odd, "fast_erff: max absolute error %.3g at x = %.9g (limit %.1e), odd",
                 worst, static_cast<double>(worst_x), kErfMaxAbsolute);
  double worst_cdf = 0.0;
  for (int i = -80000; i <= 80000; i += (kSamples < 200000 ? 40 : 1)) {
    const double t = i * 1e-4;
    const double ref = 0.5 * std::erfc(-t / std::sqrt(2.0));
    worst_cdf = std::fmax(worst_cdf, std::fabs(safepilco::fast_normal_cdf(static_cast<float>(t)) - ref));
  }
  harness::check(worst_cdf <= kErfMaxAbsolute, "fast_normal_cdf on [-8, 8]: max absolute error %.3g (limit %.1e)",
                 worst_cdf, kErfMaxAbsolute);
  const float inf = std::numeric_limits<float>::infinity();
  harness::check(safepilco::fast_erff(inf) == 1.0f && safepilco::fast_erff(-inf) == -1.0f &&
                     std::isnan(safepilco::fast_erff(std::numeric_limits<float>::quiet_NaN())) &&
                     safepilco::fast_erff(0.0f) == 0.0f && safepilco::fast_normal_cdf(-inf) == 0.0f &&
                     safepilco::fast_normal_cdf(inf) == 1.0f,
                 "fast_erff(+-Inf) == +-1, erf(NaN) is NaN, erf(0) == 0, cdf(-Inf) == 0, cdf(Inf) == 1");
}

}  // namespace

int main() {
  test_exp();
  test_exp2_nonpositive();
  test_sin();
  test_erf();
  return harness::finish();
}
