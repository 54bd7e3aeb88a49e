// The (a, b) output-pair block of gp0/gp2 moment matching: the n x n matrix L of algorithm.md 3.4,
// never stored whole (row blocks stay in cache), and the gradient of its covariance term. That
// term enters S(a, b) with a scalar adjoint, so its gradient for a unit adjoint is computed in the
// forward pass and the reverse pass only scales it. Internal to moment_matching.cc.
#ifndef SAFEPILCO_CORE_SRC_MOMENT_MATCHING_PAIR_H_
#define SAFEPILCO_CORE_SRC_MOMENT_MATCHING_PAIR_H_

#include <Eigen/Dense>

#include "safepilco/core/gp_posterior.h"
#include "safepilco/core/moment_matching.h"

namespace safepilco::core {

// Per-thread scratch, reused across pairs and calls. Rows padded to kPairRowAlign for the vector
// kernel. Every value pair_forward reads it wrote first in the same call.
struct PairWorkspace {
  Eigen::MatrixXd G, L;       // one row block of G = (beta_a beta_b' - delta iK_a) .* L and of L
  Eigen::MatrixXd iiQ2;       // 2 nu Lambda_a^-1 Q (n_pad x D)
  Eigen::VectorXd ea, ba;     // row part of the exponent, beta_a (padding: -inf, 0)
  Eigen::VectorXd eb;         // column part of the exponent (n_pad, the first n used)
  Eigen::VectorXd r, c;       // row and column sums of G (n_pad: padding rows 0)
  Eigen::VectorXd c_partial;  // the column sums' partial sums (pair_block's col_sum: n x kPairRowAlign)
  Eigen::MatrixXd P1, P2;     // G nu Lambda_b^-1 (n_pad x D), G' nu Lambda_a^-1 (n x D)
  Eigen::VectorXd Lb, La;     // L beta_b, L' beta_a
  Eigen::MatrixXd dq_rows;    // the right-hand factors of the gradient's D x D sums (n_pad x D)
  // Diagonal pairs: G and L left of and on the diagonal blocks (row blocks of 8 x n, block i0 at
  // i0 * n; above the diagonal blocks unused) and beta_a padded to n_pad rows.
  Eigen::VectorXd W, WL;
  Eigen::VectorXd bpad;
};

// rows rounded up to a multiple of kPairRowAlign: the rows the pair kernels work on.
Eigen::Index padded_rows(Eigen::Index rows);

// R, R^-1, Xi = R^-1 s (symmetrised), t = det(R)^-1/2.
void setup_pair(const GpMomentTape& tape, Eigen::Index a, Eigen::Index b, GpMomentTape::Pair* pair);

// An n x n matrix in the row blocks pair_forward works on: block i0 (rows i0 .. i0 + B, padded
// with zero rows to a multiple of kPairRowAlign) column-major and contiguous from offset i0 * n.
Eigen::VectorXd pack_row_blocks(const Eigen::MatrixXd& m);

// pair->sum = sum(G); with a tape (gradient) also pair->unit = the gradient of t * sum for a unit
// adjoint; with model, its model part too (beta, inputs, hyperparameters). ik_blocks: iK_a
// packed by pack_row_blocks for gp0's trace term (a == b), else null. symmetric: a diagonal pair
// (a == b) computes each symmetric pair of row blocks once, the lower one, and mirrors it (about
// half the exps; the sums round differently from the full computation, within 1e-12 relative of
// the sums of magnitudes); false computes every element (kept for the tests that pin the two).
void pair_forward(const GpPosterior& gp, const GpMomentTape& tape, Eigen::Index a, Eigen::Index b,
                  const double* ik_blocks, bool gradient, bool model, bool symmetric, PairWorkspace* ws,
                  GpMomentTape::Pair* pair);

}  // namespace safepilco::core

#endif  // SAFEPILCO_CORE_SRC_MOMENT_MATCHING_PAIR_H_
