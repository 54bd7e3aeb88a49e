// The (a, b) output-pair block of gp0/gp2 moment matching: the n x n matrix L of algorithm.md 3.4
// and its reverse pass. Internal to moment_matching.cpp.
#ifndef SAFEPILCO_CORE_SRC_MOMENT_MATCHING_PAIR_H_
#define SAFEPILCO_CORE_SRC_MOMENT_MATCHING_PAIR_H_

#include <Eigen/Dense>

#include "safepilco/core/gp_posterior.h"
#include "safepilco/core/moment_matching.h"

namespace safepilco::core {

// Per-thread scratch, reused across pairs.
struct PairWorkspace {
  Eigen::MatrixXd ii, ij;   // nu Lambda_a^-1, nu Lambda_b^-1 (n x D)
  Eigen::VectorXd ka, kb;   // log sf^2 - nu' Lambda^-1 nu / 2 (n)
  Eigen::MatrixXd L;        // n x n
  Eigen::MatrixXd P1, P2;   // n x D
};

struct PairAdjoint {
  bool used = false;
  Eigen::VectorXd dnu_sum;        // sum_i dJ/dnu_i (D)
  Eigen::MatrixXd ds;             // D x D (not symmetrised)
  // Model adjoints (only when requested).
  Eigen::MatrixXd dnu;            // n x D
  Eigen::VectorXd dbeta_a, dbeta_b;
  Eigen::VectorXd dinv_lambda_a, dinv_lambda_b;
  double dlogsf_a = 0.0, dlogsf_b = 0.0;
};

// R, R^-1, Xi = R^-1 s (symmetrised), t = det(R)^-1/2.
void setup_pair(const GpPosterior& gp, const GpMomentTape& tape, Eigen::Index a, Eigen::Index b,
                GpMomentTape::Pair* pair);

// ws->L = L_ab; also fills ws->ii, ij, ka, kb.
void fill_pair_exponential(const GpPosterior& gp, const GpMomentTape& tape, Eigen::Index a,
                           Eigen::Index b, const GpMomentTape::Pair& pair, PairWorkspace* ws);

// Adjoint of omega * t * pair.sum (+ omega sf_a^2 for the full-GP diagonal).
void pair_backward(const GpPosterior& gp, const GpMomentTape& tape, Eigen::Index a, Eigen::Index b,
                   double omega, bool full, bool want_model, PairWorkspace* ws, PairAdjoint* out);

}  // namespace safepilco::core

#endif  // SAFEPILCO_CORE_SRC_MOMENT_MATCHING_PAIR_H_
