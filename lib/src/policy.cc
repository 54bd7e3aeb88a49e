#include "safepilco/policy.h"

#include <array>
#include <utility>

#include "linear_actions.h"
#include "safepilco/fast_math.h"

namespace safepilco {
namespace {

// RBF kernels specialised on the state dimension D (1 .. kMaxStateDim, chosen through a table at
// run time): the inner loops unroll completely and the per-output inputs stay in registers. The
// linear policy is linear_actions.h.

// Loads centres[0 .. D) into c[0 .. D) and advances centres by D.
#if defined(__ARM_FP) && (__ARM_FP & 4) && defined(__thumb2__)
// Single-precision FPU (Cortex-M4F and up): one VLDM instead of D VLDRs. Explicit register
// variables are the documented way to pin asm operands to s16 .. s31; the compiler then reads
// them like any other value. Larger D uses plain loads.
#define SAFEPILCO_VLDM(list, ...) \
  asm("vldmia %[p]!, " list : [p] "+r"(centres), __VA_ARGS__ : "m"(*reinterpret_cast<const float(*)[D]>(centres)))
template <std::size_t D>
inline void load_centre(const float*& centres, float* c) {
  if constexpr (D > 16) {
    for (std::size_t d = 0; d < D; ++d) c[d] = centres[d];
    centres += D;
  } else {
    register float c0 asm("s16") = 0.0f, c1 asm("s17") = 0.0f, c2 asm("s18") = 0.0f, c3 asm("s19") = 0.0f;
    register float c4 asm("s20") = 0.0f, c5 asm("s21") = 0.0f, c6 asm("s22") = 0.0f, c7 asm("s23") = 0.0f;
    register float c8 asm("s24") = 0.0f, c9 asm("s25") = 0.0f, c10 asm("s26") = 0.0f, c11 asm("s27") = 0.0f;
    register float c12 asm("s28") = 0.0f, c13 asm("s29") = 0.0f, c14 asm("s30") = 0.0f, c15 asm("s31") = 0.0f;
    if constexpr (D == 1) SAFEPILCO_VLDM("{s16}", "=t"(c0));
    if constexpr (D == 2) SAFEPILCO_VLDM("{s16-s17}", "=t"(c0), "=t"(c1));
    if constexpr (D == 3) SAFEPILCO_VLDM("{s16-s18}", "=t"(c0), "=t"(c1), "=t"(c2));
    if constexpr (D == 4) SAFEPILCO_VLDM("{s16-s19}", "=t"(c0), "=t"(c1), "=t"(c2), "=t"(c3));
    if constexpr (D == 5) SAFEPILCO_VLDM("{s16-s20}", "=t"(c0), "=t"(c1), "=t"(c2), "=t"(c3), "=t"(c4));
    if constexpr (D == 6) SAFEPILCO_VLDM("{s16-s21}", "=t"(c0), "=t"(c1), "=t"(c2), "=t"(c3), "=t"(c4), "=t"(c5));
    if constexpr (D == 7) {
      SAFEPILCO_VLDM("{s16-s22}", "=t"(c0), "=t"(c1), "=t"(c2), "=t"(c3), "=t"(c4), "=t"(c5), "=t"(c6));
    }
    if constexpr (D == 8) {
      SAFEPILCO_VLDM("{s16-s23}", "=t"(c0), "=t"(c1), "=t"(c2), "=t"(c3), "=t"(c4), "=t"(c5), "=t"(c6), "=t"(c7));
    }
    if constexpr (D == 9) {
      SAFEPILCO_VLDM("{s16-s24}", "=t"(c0), "=t"(c1), "=t"(c2), "=t"(c3), "=t"(c4), "=t"(c5), "=t"(c6), "=t"(c7),
                     "=t"(c8));
    }
    if constexpr (D == 10) {
      SAFEPILCO_VLDM("{s16-s25}", "=t"(c0), "=t"(c1), "=t"(c2), "=t"(c3), "=t"(c4), "=t"(c5), "=t"(c6), "=t"(c7),
                     "=t"(c8), "=t"(c9));
    }
    if constexpr (D == 11) {
      SAFEPILCO_VLDM("{s16-s26}", "=t"(c0), "=t"(c1), "=t"(c2), "=t"(c3), "=t"(c4), "=t"(c5), "=t"(c6), "=t"(c7),
                     "=t"(c8), "=t"(c9), "=t"(c10));
    }
    if constexpr (D == 12) {
      SAFEPILCO_VLDM("{s16-s27}", "=t"(c0), "=t"(c1), "=t"(c2), "=t"(c3), "=t"(c4), "=t"(c5), "=t"(c6), "=t"(c7),
                     "=t"(c8), "=t"(c9), "=t"(c10), "=t"(c11));
    }
    if constexpr (D == 13) {
      SAFEPILCO_VLDM("{s16-s28}", "=t"(c0), "=t"(c1), "=t"(c2), "=t"(c3), "=t"(c4), "=t"(c5), "=t"(c6), "=t"(c7),
                     "=t"(c8), "=t"(c9), "=t"(c10), "=t"(c11), "=t"(c12));
    }
    if constexpr (D == 14) {
      SAFEPILCO_VLDM("{s16-s29}", "=t"(c0), "=t"(c1), "=t"(c2), "=t"(c3), "=t"(c4), "=t"(c5), "=t"(c6), "=t"(c7),
                     "=t"(c8), "=t"(c9), "=t"(c10), "=t"(c11), "=t"(c12), "=t"(c13));
    }
    if constexpr (D == 15) {
      SAFEPILCO_VLDM("{s16-s30}", "=t"(c0), "=t"(c1), "=t"(c2), "=t"(c3), "=t"(c4), "=t"(c5), "=t"(c6), "=t"(c7),
                     "=t"(c8), "=t"(c9), "=t"(c10), "=t"(c11), "=t"(c12), "=t"(c13), "=t"(c14));
    }
    if constexpr (D == 16) {
      SAFEPILCO_VLDM("{s16-s31}", "=t"(c0), "=t"(c1), "=t"(c2), "=t"(c3), "=t"(c4), "=t"(c5), "=t"(c6), "=t"(c7),
                     "=t"(c8), "=t"(c9), "=t"(c10), "=t"(c11), "=t"(c12), "=t"(c13), "=t"(c14), "=t"(c15));
    }
    const float loaded[16] = {c0, c1, c2, c3, c4, c5, c6, c7, c8, c9, c10, c11, c12, c13, c14, c15};
    for (std::size_t d = 0; d < D; ++d) c[d] = loaded[d];
  }
}
#undef SAFEPILCO_VLDM
#else
template <std::size_t D>
inline void load_centre(const float*& centres, float* c) {
  for (std::size_t d = 0; d < D; ++d) c[d] = centres[d];
  centres += D;
}
#endif

// sum_i beta_i 2^(-|z - C_i|^2) over n basis functions; C_i = centres[i * D .. i * D + D).
template <std::size_t D>
float rbf_sum(const float* z_in, const float* centres, const float* beta, std::size_t n) {
  float z[D];
#pragma GCC unroll 32
  for (std::size_t d = 0; d < D; ++d) z[d] = z_in[d];
  float sum = 0.0f;
  for (std::size_t i = 0; i < n; ++i) {
    float c[D];
    load_centre<D>(centres, c);
    const float t0 = z[0] - c[0];
    float exponent = -(t0 * t0);
#pragma GCC unroll 32
    for (std::size_t d = 1; d < D; ++d) {
      const float t = z[d] - c[d];
      exponent -= t * t;
    }
    sum += beta[i] * fast_exp2_nonpositive(exponent);
  }
  return sum;
}

using RbfKernel = float (*)(const float*, const float*, const float*, std::size_t);

template <std::size_t... I>
constexpr auto make_rbf_kernels(std::index_sequence<I...>) {
  return std::array<RbfKernel, sizeof...(I)>{&rbf_sum<I + 1>...};
}
constexpr auto kRbfKernels = make_rbf_kernels(std::make_index_sequence<kMaxStateDim>{});

// Out of line so that the linear path does not pay for its registers and stack.
__attribute__((noinline)) void rbf_actions(const Policy& policy, const float* state, float* action) {
  const std::size_t D = policy.state_dim, U = policy.action_dim;
  const RbfKernel kernel = kRbfKernels[D - 1];
  const float* e = policy.amplitude.data();
  const float* mean = policy.rbf.mean.data();
  const float* scale = policy.rbf.input_scale.data();
  const float* centres = policy.rbf.centres.data();
  const float* beta = policy.rbf.weights.data();
  const std::size_t N = policy.basis_count;
  float centred[kMaxStateDim];
  for (std::size_t d = 0; d < D; ++d) centred[d] = state[d] - mean[d];
  for (std::size_t a = 0; a < U; ++a, scale += D, centres += N * D, beta += N) {
    float z[kMaxStateDim];
    for (std::size_t d = 0; d < D; ++d) z[d] = centred[d] * scale[d];
    action[a] = e[a] * fast_sinf(kernel(z, centres, beta, N));
  }
}

}  // namespace

void Policy::evaluate(const float* state, float* action) const {
  if (kind != blob::PolicyKind::kLinear) return rbf_actions(*this, state, action);
  linear_actions(*this, action_dim, state, action);
}

}  // namespace safepilco
