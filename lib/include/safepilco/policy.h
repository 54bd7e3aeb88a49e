// The policies a blob can carry, in fixed-capacity float32 storage (capacity from config.h, the
// actual dims from the blob). Both use the input normalisation x~ = (x - mu) / sigma and the sin
// squash u = e .* sin(.), so that every output lies in [-e, e].
#ifndef SAFEPILCO_POLICY_H_
#define SAFEPILCO_POLICY_H_

#include <cstdint>

#include "safepilco/blob_layout.h"
#include "safepilco/config.h"
#include "safepilco/eigen.h"

namespace safepilco {

// The loader folds the input normalisation x~ = (x - mu) / sigma and the lengthscales into the
// parameters, so that a step does the least arithmetic (docs/runtime.md, "Step arithmetic").

// u_pre = W' (x - mu) + b with W' = W diag(1 / sigma). The mean is not folded into the bias:
// b - W' mu would cancel badly for states far from 0 (temperatures around 20 degC).
struct LinearPolicy {
  StateVector mean;           // D, mu
  ActionStateMatrix weights;  // U x D, W'
  ActionVector bias;          // U, b
};

// Per-output scaled coordinates, with s_ad = sqrt(log2(e) / 2) / l_ad:
//   z_ad = (x_d - mu_d) * s_ad / sigma_d,   C_aid = c_id * s_ad,
//   u_pre,a = sum_i beta_ai 2^(-sum_d (z_ad - C_aid)^2)
//           = sum_i beta_ai exp(-1/2 sum_d ((x~_d - c_id) / l_ad)^2),
// the deterministic (zero input variance) mean of PILCO's RBF controller (MATLAB gp2, the
// reference RbfController); beta already includes (K + 1e-4 I)^-1 y.
using ScaledCentres =
    Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxActionDim, kMaxBasis * kMaxStateDim>;
struct RbfPolicy {
  StateVector mean;               // D, mu
  ActionStateMatrix input_scale;  // U x D, s_ad / sigma_d
  ScaledCentres centres;          // U x (N * D): row a holds C_a,i,d at i * D + d
  ActionBasisMatrix weights;      // U x N, beta
};

struct Policy {
  blob::PolicyKind kind = blob::PolicyKind::kLinear;
  std::uint8_t state_dim = 0;
  std::uint8_t action_dim = 0;
  std::uint16_t basis_count = 0;
  ActionVector amplitude;  // e, U
  LinearPolicy linear;     // used when kind == kLinear
  RbfPolicy rbf;           // used when kind == kRbf

  // action[0..U) = e .* sin(u_pre(x~)); state has state_dim entries. No checks: the loader
  // validated the parameters and the gate checks the state and the result.
  void evaluate(const float* state, float* action) const;
};

}  // namespace safepilco

#endif  // SAFEPILCO_POLICY_H_
