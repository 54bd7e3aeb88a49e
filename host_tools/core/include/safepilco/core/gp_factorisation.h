// The one home of the GP arithmetic of the trainer: the SE-ARD kernel matrix, the (shifted)
// Cholesky factorisation with its log-determinant and inverse, and the full-GP factorisation
// MATLAB PILCO caches in gp0/gp2 (K = k(X, X), iK = (K + sn^2 I)^-1 through the Cholesky factor,
// beta = iK y), with its reverse pass, which the RBF controller (gp2d) needs to differentiate
// through beta. GP fitting (safepilco::gp) builds its likelihoods, jitter policy and FITC on
// these primitives, so a fitted posterior and one rebuilt here from the same data and
// hyperparameters are the same bytes.
#ifndef SAFEPILCO_CORE_GP_FACTORISATION_H_
#define SAFEPILCO_CORE_GP_FACTORISATION_H_

#include <Eigen/Dense>

#include "safepilco/core/gp_posterior.h"

namespace safepilco::core {

// X with column d divided by the lengthscale exp(log_lengthscales(d)), written into Xs.
void scale_inputs(const Eigen::MatrixXd& X, const Eigen::VectorXd& log_lengthscales, Eigen::MatrixXd& Xs);
Eigen::MatrixXd scale_inputs(const Eigen::MatrixXd& X, const Eigen::VectorXd& log_lengthscales);

// K = sf2 * exp(-|a_i - b_j|^2 / 2) for rows a_i of A and b_j of B (both already scaled). The
// squared distance is expanded as |a|^2 + |b|^2 - 2 a.b (as MATLAB's maha.m) and clamped at 0.
// K is resized only if its shape differs, so a workspace matrix is reused without allocation.
// Throws std::invalid_argument when A and B have different numbers of columns.
void se_kernel(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double sf2, Eigen::MatrixXd& K);
Eigen::MatrixXd se_kernel(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double sf2);

// SE-ARD kernel matrix k(x, x) of one output: sf^2 exp(-1/2 sum_d (x_id - x_jd)^2 / l_d^2), hyp
// column in MATLAB layout (D+2: log l, log sf, log sn). The same arithmetic as the two above.
Eigen::MatrixXd se_kernel(const Eigen::MatrixXd& x, const Eigen::VectorXd& hyp_column);

// L (lower triangle of `factor`) with L L' = K + shift I. False when K is not square, K or shift
// is not finite, or a pivot is not positive and finite (then `factor` holds no factor). The
// caller owns any jitter policy (GP fitting retries with a larger shift).
bool shifted_cholesky(const Eigen::MatrixXd& K, double shift, Eigen::MatrixXd& factor);

// Which build of the dense arithmetic behind these functions runs on this CPU: "AVX2+FMA" or
// "baseline" (run.json's versions.dense_instruction_set; both agree within rounding, and every CPU
// with AVX2 gets the same bytes).
const char* dense_instruction_set();

// log det (L L') = 2 sum log diag L.
double log_det_from_factor(const Eigen::MatrixXd& factor);

// (L L')^-1 y by two triangular solves.
Eigen::VectorXd solve_with_factor(const Eigen::MatrixXd& factor, const Eigen::VectorXd& y);

// (L L')^-1 (symmetric, written into inv) by a recursive triangular inverse and a recursive
// L^-T L^-1 product (LAPACK's potri scheme: n^3 flops in all, not the 2 n^3 of two triangular
// solves against the identity). `factor` is overwritten with L^-1.
void inverse_from_factor(Eigen::MatrixXd& factor, Eigen::MatrixXd& inv);

// The sums of the full GP's NLML gradient (1/2 tr(W dK/dtheta), W = (L L')^-1 - alpha alpha'):
// trace(W), and G [xs 1] for G = W .* K (written into sums: n x (D + 1), G xs then G 1), where K
// is the kernel matrix L L' factors less its shift (n x n), xs the scaled inputs (n x D) and
// alpha = (L L')^-1 y. Reads only the lower triangle of the inverse (in w: n x n scratch), so
// costs one triangular inverse, one L^-T L^-1 and one symmetric product. `factor` is overwritten.
double nlml_gradient_sums(Eigen::MatrixXd& factor, const Eigen::MatrixXd& K, const Eigen::VectorXd& alpha,
                          const Eigen::MatrixXd& xs, Eigen::MatrixXd& w, Eigen::MatrixXd& sums);

// inputs n x D, targets n x E, hyp (D+2) x E. Per output: K = se_kernel(inputs, hyp.col(a)),
// L = shifted_cholesky(K, sn^2), beta = solve_with_factor(L, y), iK = inverse_from_factor(L).
// Throws std::runtime_error naming the output when K + sn^2 I is not positive definite (no
// silent jitter here: GP fitting owns that policy).
GpPosterior full_gp_posterior(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                              const Eigen::MatrixXd& hyp);

// Reverse pass of beta = (K(inputs, hyp) + sn^2 I)^-1 targets for the posterior gp built by
// full_gp_posterior. Adds to d_inputs (n x D), d_targets (n x E), d_hyp ((D+2) x E).
void full_gp_beta_backward(const GpPosterior& gp, const Eigen::MatrixXd& d_beta, Eigen::Ref<Eigen::MatrixXd> d_inputs,
                           Eigen::Ref<Eigen::MatrixXd> d_targets, Eigen::Ref<Eigen::MatrixXd> d_hyp);

}  // namespace safepilco::core

#endif  // SAFEPILCO_CORE_GP_FACTORISATION_H_
