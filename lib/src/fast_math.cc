#include "safepilco/fast_math.h"

namespace safepilco {

float fast_sinf_wide(float x) {
  using namespace fast_math_detail;
  // The magic-number rounding needs |x * 2/pi| < 2^22; far beyond the accurate range anyway.
  // x - x is NaN for NaN and +-Inf, 0 for huge finite x.
  constexpr float kReduceMax = 4.0e6f;
  if (!(__builtin_fabsf(x) <= kReduceMax)) return x - x;
  // Beyond kSinAccurateMax the reduction is inexact; keep the result a valid sine value.
  const float y = sin_reduced(x);
  return y > 1.0f ? 1.0f : (y < -1.0f ? -1.0f : y);
}

}  // namespace safepilco
