// The policies a blob can carry, in fixed-capacity float32 storage (capacity from config.h, the
// actual dims from the blob). Both share the input normalisation x~ = (x - mu) / sigma and the sin
// squash u = e .* sin(.), so that every output lies in [-e, e].
#ifndef SAFEPILCO_POLICY_H_
#define SAFEPILCO_POLICY_H_

#include <cstdint>

#include "safepilco/blob_layout.h"
#include "safepilco/config.h"
#include "safepilco/eigen.h"

namespace safepilco {

// x~ = (x - mean) .* inv_scale; inv_scale = 1 / sigma is computed once at load.
struct Normalisation {
  StateVector mean;
  StateVector inv_scale;
};

// u_pre = W x~ + b.
struct LinearPolicy {
  ActionStateMatrix weights;  // U x D
  ActionVector bias;          // U
};

// u_pre,a = sum_i beta_ai exp(-sum_d q_ad (x~_d - c_id)^2), q_ad = 1 / (2 l_ad^2) computed at load.
// This is the deterministic (zero input variance) mean of PILCO's RBF controller (MATLAB gp2,
// the reference RbfController); beta already includes (K + 1e-4 I)^-1.
struct RbfPolicy {
  BasisStateMatrix centres;               // N x D, shared by all outputs
  ActionStateMatrix half_inv_sq_lengths;  // U x D, q_ad
  ActionBasisMatrix weights;              // U x N, beta
};

struct Policy {
  blob::PolicyKind kind = blob::PolicyKind::kLinear;
  std::uint8_t state_dim = 0;
  std::uint8_t action_dim = 0;
  std::uint16_t basis_count = 0;
  Normalisation normalisation;
  ActionVector amplitude;  // e, U
  LinearPolicy linear;     // used when kind == kLinear
  RbfPolicy rbf;           // used when kind == kRbf

  // action[0..U) = e .* sin(u_pre(x~)); state has state_dim entries. No checks: the loader
  // validated the parameters and the gate checks the state and the result.
  void evaluate(const float* state, float* action) const;
};

}  // namespace safepilco

#endif  // SAFEPILCO_POLICY_H_
