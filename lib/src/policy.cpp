#include "safepilco/policy.h"

#include <array>
#include <utility>

#include "safepilco/fast_math.h"

namespace safepilco {
namespace {

// Kernels specialised on the state dimension D (1 .. kMaxStateDim, chosen through a table at
// run time): the inner loops unroll completely and the per-output inputs stay in registers.

// sum_i beta_i 2^(-|z - C_i|^2) over n basis functions; C_i = centres[i * D .. i * D + D).
template <std::size_t D>
float rbf_sum(const float* z_in, const float* centres, const float* beta, std::size_t n) {
  float z[D];
#pragma GCC unroll 32
  for (std::size_t d = 0; d < D; ++d) z[d] = z_in[d];
  float sum = 0.0f;
  for (std::size_t i = 0; i < n; ++i, centres += D) {
    const float t0 = z[0] - centres[0];
    float exponent = -(t0 * t0);
#pragma GCC unroll 32
    for (std::size_t d = 1; d < D; ++d) {
      const float t = z[d] - centres[d];
      exponent -= t * t;
    }
    sum += beta[i] * fast_exp2_nonpositive(exponent);
  }
  return sum;
}

// b + w . x
template <std::size_t D>
float affine(const float* w, const float* x, float b) {
  float acc = b;
#pragma GCC unroll 32
  for (std::size_t d = 0; d < D; ++d) acc += w[d] * x[d];
  return acc;
}

using RbfKernel = float (*)(const float*, const float*, const float*, std::size_t);
using AffineKernel = float (*)(const float*, const float*, float);

template <std::size_t... I>
constexpr auto make_rbf_kernels(std::index_sequence<I...>) {
  return std::array<RbfKernel, sizeof...(I)>{&rbf_sum<I + 1>...};
}
template <std::size_t... I>
constexpr auto make_affine_kernels(std::index_sequence<I...>) {
  return std::array<AffineKernel, sizeof...(I)>{&affine<I + 1>...};
}
constexpr auto kRbfKernels = make_rbf_kernels(std::make_index_sequence<kMaxStateDim>{});
constexpr auto kAffineKernels = make_affine_kernels(std::make_index_sequence<kMaxStateDim>{});

}  // namespace

void Policy::evaluate(const float* state, float* action) const {
  const std::size_t D = state_dim, U = action_dim;
  const float* e = amplitude.data();
  if (kind == blob::PolicyKind::kLinear) {
    const AffineKernel kernel = kAffineKernels[D - 1];
    const float* w = linear.weights.data();
    const float* b = linear.bias.data();
    for (std::size_t a = 0; a < U; ++a, w += D) action[a] = e[a] * fast_sinf(kernel(w, state, b[a]));
    return;
  }
  const RbfKernel kernel = kRbfKernels[D - 1];
  const float* mean = rbf.mean.data();
  const float* scale = rbf.input_scale.data();
  const float* centres = rbf.centres.data();
  const float* beta = rbf.weights.data();
  const std::size_t N = basis_count;
  float centred[kMaxStateDim];
  for (std::size_t d = 0; d < D; ++d) centred[d] = state[d] - mean[d];
  for (std::size_t a = 0; a < U; ++a, scale += D, centres += N * D, beta += N) {
    float z[kMaxStateDim];
    for (std::size_t d = 0; d < D; ++d) z[d] = centred[d] * scale[d];
    action[a] = e[a] * fast_sinf(kernel(z, centres, beta, N));
  }
}

}  // namespace safepilco
