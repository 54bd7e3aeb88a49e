// Moments of a multi-output ARD squared-exponential GP's output at an uncertain input
// x ~ N(m, s): MATLAB PILCO gp0 (full predictive covariance) and gp2 (covariance of the posterior
// mean only, the RBF-controller form). Reverse mode: backward() maps adjoints of (M, S, V) to
// adjoints of (m, s) and, for gp2, of the model (inputs, beta, hyp).
#ifndef SAFEPILCO_CORE_MOMENT_MATCHING_H_
#define SAFEPILCO_CORE_MOMENT_MATCHING_H_

#include <Eigen/Dense>
#include <vector>

#include "safepilco/core/gp_posterior.h"

namespace safepilco::core {

enum class GpMomentKind {
  kFull,      // MATLAB gp0: S includes the model uncertainty sigma_f^2 - tr(iK L), no noise
  kMeanOnly,  // MATLAB gp2: S = covariance of the posterior mean function + 1e-6 I
};

// M (E), S (E x E), V (D x E) = s^-1 cov(x, f(x)).
struct GpMoments {
  Eigen::VectorXd M;
  Eigen::MatrixXd S;
  Eigen::MatrixXd V;
};

// Adjoint (dJ/d.) of the GP *model*: for kMeanOnly callers that differentiate through the
// posterior (the RBF controller, gp2d). beta is later chained through the factorisation.
struct GpModelAdjoint {
  Eigen::MatrixXd inputs;  // n x D, direct dependence only (not through beta)
  Eigen::MatrixXd beta;    // n x E
  Eigen::MatrixXd hyp;     // (D+2) x E, direct dependence only (log sigma_n row is zero here)
};

// Forward intermediates kept for the reverse pass; reuse one tape across calls to avoid
// allocations. Opaque to callers.
struct GpMomentTape {
  Eigen::VectorXd m;
  Eigen::MatrixXd s;
  Eigen::MatrixXd nu;                      // n x D, inputs - m'
  Eigen::MatrixXd inv_lambda;              // D x E, 1 / l^2
  std::vector<Eigen::MatrixXd> A;          // E, (s + Lambda_a)^-1
  Eigen::VectorXd c;                       // E
  Eigen::MatrixXd q;                       // n x E
  Eigen::VectorXd M;                       // E (without target_offset)
  std::vector<Eigen::MatrixXd> scaled_nu;  // E, nu Lambda_a^-1, zero rows below to a multiple of 8
  Eigen::MatrixXd log_k;                   // n x E, log sf_a^2 - nu' Lambda_a^-1 nu / 2
  // Gradient of the pair's covariance term t * sum for a unit adjoint (filled by a forward pass
  // with a tape; the reverse pass scales it by the adjoint of S(a, b)).
  struct PairGradient {
    Eigen::VectorXd dnu_sum;  // sum_i d/dnu_i (D)
    Eigen::MatrixXd ds;       // D x D
    Eigen::MatrixXd dnu;      // gp2 model part: n x D
    Eigen::VectorXd dbeta_a, dbeta_b;
    Eigen::VectorXd dinv_lambda_a, dinv_lambda_b;
    double dlogsf_a = 0.0, dlogsf_b = 0.0;
  };
  struct Pair {
    Eigen::MatrixXd Rinv;  // R^-1
    Eigen::MatrixXd Xi;    // R^-1 s (symmetric)
    double t = 0.0;        // det(R)^-1/2
    double sum = 0.0;      // sum((beta_a beta_b' - delta iK_a) .* L)
    PairGradient unit;
  };
  std::vector<Pair> pairs;  // a >= b, index a*(a+1)/2 + b
};

class GpMomentMatcher {
 public:
  // The matcher keeps a pointer: gp must outlive it and not change while it is used.
  GpMomentMatcher(const GpPosterior& gp, GpMomentKind kind);

  const GpPosterior& posterior() const { return *gp_; }
  GpMomentKind kind() const { return kind_; }

  // m: D, s: D x D (symmetric positive semi-definite). tape may be null (no reverse pass).
  GpMoments forward(const Eigen::VectorXd& m, const Eigen::MatrixXd& s, GpMomentTape* tape) const;

  // Reverse pass for the call that filled tape. dM (E), dS (E x E), dV (D x E); empty = zero.
  // Adds to dm (D) and ds (D x D, symmetric part). model may be null; if not, it is overwritten
  // (kMeanOnly only: the gp0 model is data, not a parameter; std::invalid_argument otherwise).
  void backward(const GpMomentTape& tape, const Eigen::VectorXd& dM, const Eigen::MatrixXd& dS,
                const Eigen::MatrixXd& dV, Eigen::Ref<Eigen::VectorXd> dm, Eigen::Ref<Eigen::MatrixXd> ds,
                GpModelAdjoint* model) const;

 private:
  const GpPosterior* gp_;
  GpMomentKind kind_;
  // kFull: each iK_a re-laid out in the row blocks the pair kernel reads (contiguous per block),
  // made once here because the posterior does not change while the matcher is used.
  std::vector<Eigen::VectorXd> ik_blocks_;
};

// The instruction set the moment-matching kernel runs with on this CPU, chosen at run time:
// "AVX3" (AVX-512), "AVX2" (with FMA), "SSE4" or "SCALAR". Results agree within the parity
// tolerances on all of them and are the same bytes on those with FMA (AVX2, AVX3).
const char* moment_matching_instruction_set();

}  // namespace safepilco::core

#endif  // SAFEPILCO_CORE_MOMENT_MATCHING_H_
