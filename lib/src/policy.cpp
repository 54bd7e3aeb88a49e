#include "safepilco/policy.h"

#include "safepilco/fast_math.h"

namespace safepilco {
namespace {

// u_pre,a = sum_i beta_ai exp(-sum_d q_ad (x~_d - c_id)^2). The squared differences of basis i
// are shared by all outputs; raw loops over the packed row-major storage keep the step short.
void rbf_pre_squash(const RbfPolicy& rbf, const float* xn, std::size_t D, std::size_t U, std::size_t N, float* pre) {
  const float* centre = rbf.centres.data();
  const float* q = rbf.half_inv_sq_lengths.data();
  const float* beta = rbf.weights.data();
  for (std::size_t a = 0; a < U; ++a) pre[a] = 0.0f;
  float d2[kMaxStateDim];
  for (std::size_t i = 0; i < N; ++i, centre += D) {
    for (std::size_t d = 0; d < D; ++d) {
      const float t = xn[d] - centre[d];
      d2[d] = t * t;
    }
    for (std::size_t a = 0; a < U; ++a) {
      const float* qa = q + a * D;
      float m = 0.0f;
      for (std::size_t d = 0; d < D; ++d) m += qa[d] * d2[d];
      pre[a] += beta[a * N + i] * fast_expf(-m);
    }
  }
}

void linear_pre_squash(const LinearPolicy& linear, const float* xn, std::size_t D, std::size_t U, float* pre) {
  const float* w = linear.weights.data();
  const float* b = linear.bias.data();
  for (std::size_t a = 0; a < U; ++a, w += D) {
    float acc = b[a];
    for (std::size_t d = 0; d < D; ++d) acc += w[d] * xn[d];
    pre[a] = acc;
  }
}

}  // namespace

void Policy::evaluate(const float* state, float* action) const {
  const std::size_t D = state_dim, U = action_dim;
  const float* mean = normalisation.mean.data();
  const float* inv_scale = normalisation.inv_scale.data();
  float xn[kMaxStateDim];
  for (std::size_t d = 0; d < D; ++d) xn[d] = (state[d] - mean[d]) * inv_scale[d];
  float pre[kMaxActionDim];
  if (kind == blob::PolicyKind::kRbf) {
    rbf_pre_squash(rbf, xn, D, U, basis_count, pre);
  } else {
    linear_pre_squash(linear, xn, D, U, pre);
  }
  const float* e = amplitude.data();
  for (std::size_t a = 0; a < U; ++a) action[a] = e[a] * fast_sinf(pre[a]);
}

}  // namespace safepilco
