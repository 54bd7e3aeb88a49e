// Single-precision exp and sin for the policy step: branch-light, table-free, no libm, no
// double. Accuracy (measured against double over dense sampling, tests/runtime/test_fast_math.cpp;
// figures in docs/runtime.md):
//   fast_expf: relative error <= 6e-7 on [-86, 88]; 0 below -86 (true value < 5e-38), +Inf above
//              88, NaN for NaN.
//   fast_sinf: absolute error <= 2e-7 for |x| <= 6433; any finite x gives a value in [-1, 1]
//              (inaccurate beyond 6433, 0 beyond 4e6); NaN for non-finite x.
// Range reduction is Cody-Waite with 12-bit leading constants (the products n * hi are exact);
// the kernels are near-minimax polynomials (Chebyshev interpolation, coefficients from a
// long-double fit). Both rely on round-to-nearest and must not be built with -ffast-math.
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

}  // namespace fast_math_detail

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
  const float r = (x - n * kLn2Hi) - n * kLn2Lo;  // |r| <= ln2 / 2
  // exp(r) = 1 + r + r^2 k(r)
  const float k =
      5.000000000e-01f + r * (1.666657776e-01f + r * (4.166655615e-02f + r * (8.363173343e-03f + r * 1.392617589e-03f)));
  const float p = 1.0f + r + (r * r) * k;
  const std::uint32_t exponent = (bits_of(shifted) - bits_of(kRoundMagic)) << 23;  // n in [-125, 127]
  return float_of(bits_of(p) + exponent);
}

inline float fast_sinf(float x) {
  using namespace fast_math_detail;
  if (x - x != 0.0f) return x - x;  // NaN for NaN and +-Inf
  // The magic-number rounding needs |x * 2/pi| < 2^22; far beyond the accurate range anyway.
  constexpr float kReduceMax = 4.0e6f;
  if (!(x <= kReduceMax && x >= -kReduceMax)) return 0.0f;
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
