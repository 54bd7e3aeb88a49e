// Single-precision exp and sin for the policy step: table-free, no libm, no double. Accuracy
// (measured against double over dense sampling by tests/runtime/test_fast_math.cpp; figures and
// method in docs/runtime.md):
//   fast_exp2_nonpositive: relative error <= 2e-7 on [-125, 0]; for t < -125 it returns 2^-125
//              (absolute error < 3e-38). For t <= 0 or -Inf only (the RBF kernel's argument).
//   fast_expf: relative error <= 2e-7 on [-86, 88]; 0 below -86 (true value < 5e-38), +Inf above
//              88, NaN for NaN.
//   fast_sinf: absolute error <= 1.5e-7 for |x| <= 6433; any finite x gives a value in [-1, 1]
//              (inaccurate beyond 6433, 0 beyond 4e6); NaN for non-finite x.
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

inline float fast_sinf(float x) {
  using namespace fast_math_detail;
  // The magic-number rounding needs |x * 2/pi| < 2^22; far beyond the accurate range anyway.
  // One compare (__builtin_fabsf is one instruction, never a libm call) rejects NaN, +-Inf and
  // huge x; x - x is then NaN for the first two and 0 for the last.
  constexpr float kReduceMax = 4.0e6f;
  if (!(__builtin_fabsf(x) <= kReduceMax)) return x - x;
  constexpr float k2OverPi = 6.366197467e-01f;
  constexpr float kPio2Hi = 1.570800781e+00f;  // 12 significant bits each: n * hi, n * mid exact
  constexpr float kPio2Mid = -4.453584552e-06f;
  constexpr float kPio2Lo = -8.705515753e-10f;
  const float shifted = x * k2OverPi + kRoundMagic;
  const float n = shifted - kRoundMagic;
  const float r = ((x - n * kPio2Hi) - n * kPio2Mid) - n * kPio2Lo;  // |r| <= pi/4 (+ rounding)
  const float s = r * r;
  const std::uint32_t quadrant = bits_of(shifted) - bits_of(kRoundMagic);
  float y;
  if (quadrant & 1u) {
    y = 1.0f - 0.5f * s + (s * s) * (4.166666418e-02f + s * (-1.388830249e-03f + s * 2.454794230e-05f));
  } else {
    y = r + (r * s) * (-1.666666418e-01f + s * (8.332747966e-03f + s * -1.958789071e-04f));
  }
  if (quadrant & 2u) y = -y;
  // Beyond the accurate range the reduction is inexact; keep the result a valid sine value.
  return y > 1.0f ? 1.0f : (y < -1.0f ? -1.0f : y);
}

}  // namespace safepilco

#endif  // SAFEPILCO_FAST_MATH_H_
