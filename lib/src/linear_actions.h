// The linear policy's step, u = e .* sin(W' (x - mu) + b), as one inline function: included by
// Policy::evaluate and inlined into the Controller's fast path (controller_step.cc), so that a
// linear control step is a single function with no call and no dispatch.
#ifndef SAFEPILCO_SRC_LINEAR_ACTIONS_H_
#define SAFEPILCO_SRC_LINEAR_ACTIONS_H_

#include <cstddef>

#include "safepilco/config.h"
#include "safepilco/fast_math.h"
#include "safepilco/policy.h"

namespace safepilco {

// acc + sum_d w[d] (x[d] - m[d]) over d = 0 .. D-1 (D <= kMaxStateDim), in that order. The last
// kUnrolled terms are one straight run of multiply-adds at constant offsets from the ends of the
// arrays, entered by a jump on D (Duff's device): the speed of a kernel specialised on D, with
// one copy of the code for every D. A capacity above kUnrolled runs the leading terms in a loop.
inline __attribute__((always_inline)) float centred_dot(const float* w, const float* x, const float* m, std::size_t D,
                                                        float acc) {
  constexpr std::size_t kUnrolled = 16;
  if (D - 1 >= kMaxStateDim) __builtin_unreachable();  // 1 <= D <= capacity (the loader); prunes the jump
  if constexpr (kMaxStateDim > kUnrolled) {
    for (; D > kUnrolled; --D, ++w, ++x, ++m) acc += *w * (*x - *m);
  }
  const float* we = w + D;
  const float* xe = x + D;
  const float* me = m + D;
// An unrolled switch, four cases a line: kept from the formatter, which would stagger it.
// clang-format off
#define SAFEPILCO_TERM(k) \
  case k:                 \
    acc += we[-(k)] * (xe[-(k)] - me[-(k)]); \
    [[fallthrough]];
  switch (D) {
    SAFEPILCO_TERM(16) SAFEPILCO_TERM(15) SAFEPILCO_TERM(14) SAFEPILCO_TERM(13)
    SAFEPILCO_TERM(12) SAFEPILCO_TERM(11) SAFEPILCO_TERM(10) SAFEPILCO_TERM(9)
    SAFEPILCO_TERM(8) SAFEPILCO_TERM(7) SAFEPILCO_TERM(6) SAFEPILCO_TERM(5)
    SAFEPILCO_TERM(4) SAFEPILCO_TERM(3) SAFEPILCO_TERM(2) SAFEPILCO_TERM(1)
    default:
      break;
  }
#undef SAFEPILCO_TERM
  // clang-format on
  return acc;
}

// action[0 .. U) = e .* sin(b + W' (x - mu)), U = policy.action_dim (a caller that knows U as a
// constant passes it, so that the loop disappears). x - mu is formed again for every action: for
// U = 1 that is the least work, and for U = 2 it costs the same as keeping it in memory.
inline __attribute__((always_inline)) void linear_actions(const Policy& policy, std::size_t U, const float* state,
                                                          float* action) {
  const std::size_t D = policy.state_dim;
  const float* w = policy.linear.weights.data();
  const float* m = policy.linear.mean.data();
  const float* b = policy.linear.bias.data();
  const float* e = policy.amplitude.data();
  for (std::size_t a = 0; a < U; ++a, w += D) {
    action[a] = e[a] * fast_sinf(centred_dot(w, state, m, D, b[a]));
  }
}

}  // namespace safepilco

#endif  // SAFEPILCO_SRC_LINEAR_ACTIONS_H_
