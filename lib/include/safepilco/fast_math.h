// Single-precision exp and sin for the policy step: table-free, no libm, no double. Accuracy
// (measured against double over dense sampling by tests/runtime/fast_math_test.cc; figures and
// method in docs/runtime.md):
//   fast_exp2_nonpositive: relative error <= 2e-7 on [-125, 0]; for t < -125 it returns 2^-125
//              (absolute error < 3e-38). For t <= 0 or -Inf only (the RBF kernel's argument).
//   fast_expf: relative error <= 2e-7 on [-86, 88]; 0 below -86 (true value < 5e-38), +Inf above
//              88, NaN for NaN.
//   fast_sinf: absolute error <= 1.5e-7 for |x| <= 6433; any finite x gives a value in [-1, 1]
//              (inaccurate beyond 6433, 0 beyond 4e6); NaN for non-finite x.
//   fast_erff: absolute error <= 4e-7 for every finite x (Abramowitz & Stegun 7.1.26 from |x| =
//              0.5, whose own error is 1.5e-7, plus float32 rounding; the series below); +-1 for
//              +-Inf, NaN for NaN; odd, and
//              fast_normal_cdf = (1 + fast_erff(t / sqrt 2)) / 2 within 1.5e-7 + rounding.
// Range reduction rounds with the 1.5 * 2^23 trick; Cody-Waite constants have 12 significant
// bits so that n * hi is exact. Kernels are near-minimax polynomials (Chebyshev interpolation of
// a long-double fit). Needs round-to-nearest; must not be built with -ffast-math.
#ifndef SAFEPILCO_FAST_MATH_H_
#define SAFEPILCO_FAST_MATH_H_

#include <cstdint>
#include <cstring>

namespace safepilco {
namespace fast_math_detail {

inline std::uint32_t bits_of(float x) {
  std::uint32_t u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}
inline float float_of(std::uint32_t u) {
  float x;
  std::memcpy(&x, &u, sizeof x);
  return x;
}

// Adding then subtracting 1.5 * 2^23 rounds |t| < 2^22 to the nearest integer; the low mantissa
// bits of the sum are that integer (two's complement), without a float -> int conversion.
inline constexpr float kRoundMagic = 12582912.0f;

// 2^f for f in [-1/2, 1/2] (slightly beyond is fine): 1 + f g(f), a value in [0.707, 1.415].
// g is evaluated by Estrin's scheme: fewer dependent steps and register copies than Horner.
inline float exp2_poly(float f) {
  const float f2 = f * f;
  const float g01 = 6.931471825e-01f + f * 2.402265072e-01f;
  const float g23 = 5.550356954e-02f + f * 9.618083015e-03f;
  const float g45 = 1.339086331e-03f + f * 1.545316336e-04f;
  const float g = g01 + f2 * (g23 + f2 * g45);
  return 1.0f + f * g;
}

// p * 2^n where `shifted` = n + kRoundMagic; p in [0.707, 1.415] and n in [-125, 127] stay normal.
inline float scale_pow2(float p, float shifted) {
  return float_of(bits_of(p) + ((bits_of(shifted) - bits_of(kRoundMagic)) << 23));
}

}  // namespace fast_math_detail

// 2^t for t <= 0 (the RBF kernel: t = -log2(e)/2 * squared distance). Not for NaN or t > 0.
inline float fast_exp2_nonpositive(float t) {
  using namespace fast_math_detail;
  constexpr float kMin = -125.0f;
  t = t < kMin ? kMin : t;
  const float shifted = t + kRoundMagic;
  return scale_pow2(exp2_poly(t - (shifted - kRoundMagic)), shifted);  // t - n is exact
}

inline float fast_expf(float x) {
  using namespace fast_math_detail;
  constexpr float kMin = -86.0f;
  constexpr float kMax = 88.0f;
  if (!(x >= kMin)) return x != x ? x : 0.0f;
  if (x > kMax) return float_of(0x7f800000u);
  constexpr float kLog2e = 1.442695022e+00f;
  constexpr float kLn2Hi = 6.931152344e-01f;  // 12 significant bits: n * kLn2Hi is exact
  constexpr float kLn2Lo = 3.194618330e-05f;
  const float shifted = x * kLog2e + kRoundMagic;
  const float n = shifted - kRoundMagic;
  const float r = (x - n * kLn2Hi) - n * kLn2Lo;  // |r| <= ln2 / 2, accurate
  return scale_pow2(exp2_poly(r * kLog2e), shifted);
}

namespace fast_math_detail {

// Below this |x| the reduction is accurate: n = round(x 2/pi) <= 4095 has 12 bits, so n * hi and
// n * mid are exact.
inline constexpr float kSinAccurateMax = 6433.0f;

// sin(x) for |x| <= kSinAccurateMax, in [-1, 1] without a clamp. Proof: |r| <= pi/4 + 7e-5 (the
// roundings of n and of 2/pi), so the sine kernel stays below sin(0.79) + 1e-6 < 0.72 in
// magnitude. The cosine kernel is 1 - s/2 + s^2 h(s) with s = r^2 <= 0.62 and 0 < h < 1/24 (its
// coefficients), so its exact value is at most 1 - 0.47 s. If s < 2^-24, 1 - s/2 rounds to 1 and
// so does 1 + s^2 h. Otherwise 1 - s/2 rounds with an error of at most 2^-25 (half an ulp below
// 1), so the sum before the last rounding is at most 1 - 0.47 s + 2^-25 < 1 + 2^-24 (half an ulp
// above 1) and rounds to at most 1. It is above 0.7, so its negation is in range as well.
// tests/runtime/fast_math_test.cc checks |y| <= 1 over the whole dense sampling too.
inline float sin_reduced(float x) {
  constexpr float k2OverPi = 6.366197467e-01f;
  constexpr float kPio2Hi = 1.570800781e+00f;  // 12 significant bits each: n * hi, n * mid exact
  constexpr float kPio2Mid = -4.453584552e-06f;
  constexpr float kPio2Lo = -8.705515753e-10f;
  const float shifted = x * k2OverPi + kRoundMagic;
  const float n = shifted - kRoundMagic;
  const float r = ((x - n * kPio2Hi) - n * kPio2Mid) - n * kPio2Lo;  // |r| <= pi/4 (+ rounding)
  const float s = r * r;
  // n mod 4 is in the low bits of `shifted` as they are: kRoundMagic's low mantissa bits are 0.
  const std::uint32_t quadrant = bits_of(shifted);
  float y;
  if (quadrant & 1u) {
    y = 1.0f - 0.5f * s + (s * s) * (4.166666418e-02f + s * (-1.388830249e-03f + s * 2.454794230e-05f));
  } else {
    y = r + (r * s) * (-1.666666418e-01f + s * (8.332747966e-03f + s * -1.958789071e-04f));
  }
  return (quadrant & 2u) ? -y : y;
}

}  // namespace fast_math_detail

// fast_sinf beyond the accurate range, NaN and +-Inf (lib/src/fast_math.cc): out of line, so
// that the common case carries neither the guard's second compare nor the clamp.
float fast_sinf_wide(float x);

inline float fast_sinf(float x) {
  using namespace fast_math_detail;
  // One compare (__builtin_fabsf is one instruction, never a libm call) sends NaN, +-Inf and
  // |x| > kSinAccurateMax to the out-of-line path.
  if (__builtin_expect(!(__builtin_fabsf(x) <= kSinAccurateMax), 0)) return fast_sinf_wide(x);
  return sin_reduced(x);
}

// erf(x) = 1 - t (a1 + t (a2 + t (a3 + t (a4 + t a5)))) exp(-x^2), t = 1 / (1 + p |x|), odd in x
// (the predictive gate's normal probabilities): one division and one fast_expf. Below |x| = 0.5,
// where 1 - (...) cancels, the Maclaurin series to x^11 (truncation < 2e-8).
inline float fast_erff(float x) {
  const float ax = __builtin_fabsf(x);
  if (ax < 0.5f) {
    const float s = x * x;
    return x * (1.128379167f +
                s * (-0.3761263890f +
                     s * (0.1128379167f + s * (-0.02686617064f + s * (0.005223977625f + s * -0.0008548327024f)))));
  }
  const float t = 1.0f / (1.0f + 0.3275911f * ax);
  const float poly =
      t * (0.254829592f + t * (-0.284496736f + t * (1.421413741f + t * (-1.453152027f + t * 1.061405429f))));
  const float y = 1.0f - poly * fast_expf(-ax * ax);
  return x < 0.0f ? -y : y;
}

// P(X <= t) for a standard normal X.
inline float fast_normal_cdf(float t) { return 0.5f + 0.5f * fast_erff(t * 0.70710678118654752f); }

}  // namespace safepilco

#endif  // SAFEPILCO_FAST_MATH_H_
