// Dense Jacobians of a moment-matching block in MATLAB's vec layout (reference-vectors.md 4.3),
// assembled row by row from the block's reverse pass: row r of d(out_k)/d(.) is the gradient for
// the adjoint that is 1 at element r (column-major) of output k and 0 elsewhere. Used for parity
// checks and tests; the optimiser only ever needs the reverse pass.
#ifndef SAFEPILCO_CORE_JACOBIAN_H_
#define SAFEPILCO_CORE_JACOBIAN_H_

#include <Eigen/Dense>
#include <functional>
#include <utility>
#include <vector>

namespace safepilco::core {

struct BlockGradient {
  Eigen::VectorXd dm;  // D
  Eigen::MatrixXd ds;  // D x D
  Eigen::VectorXd dp;  // parameters (may be empty)
};

// Per output k: dm[k] numel(out_k) x D, ds[k] numel(out_k) x D^2 (column p + q D = d/ds(p, q)),
// dp[k] numel(out_k) x P.
struct BlockJacobians {
  std::vector<Eigen::MatrixXd> dm, ds, dp;
};

using BlockVjp = std::function<BlockGradient(const std::vector<Eigen::MatrixXd>& output_adjoints)>;

BlockJacobians block_jacobians(const std::vector<std::pair<Eigen::Index, Eigen::Index>>& output_shapes,
                               const BlockVjp& vjp);

}  // namespace safepilco::core

#endif  // SAFEPILCO_CORE_JACOBIAN_H_
