#include "full_gp.h"

#include <cmath>

#include "jitter.h"
#include "safepilco/core/gp_factorisation.h"

namespace safepilco::gp::detail {
namespace {

constexpr double kLog2Pi = 1.8378770664093454835606594728112;

// Kernel matrix and the Cholesky factor of K + sn^2 I (+ jitter) into the workspace.
CholeskyOutcome factorise(const Eigen::MatrixXd& X, const Eigen::VectorXd& h, const JitterPolicy* jitter,
                          FullGpWorkspace& ws) {
  const Eigen::Index D = X.cols();
  core::scale_inputs(X, h.head(D), ws.Xs);
  core::se_kernel(ws.Xs, ws.Xs, std::exp(2.0 * h(D)), ws.K);
  return jittered_cholesky(ws.K, std::exp(2.0 * h(D + 1)), jitter, ws.L);
}

}  // namespace

FullGpEval full_gp_nlml(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& h,
                        const JitterPolicy* jitter, bool gradient, FullGpWorkspace& ws) {
  const Eigen::Index n = X.rows();
  const Eigen::Index D = X.cols();
  const CholeskyOutcome chol = factorise(X, h, jitter, ws);
  FullGpEval out;
  out.jitter = chol.jitter;
  out.failures = chol.failures;
  if (!chol.ok) return out;
  const Eigen::VectorXd alpha = core::solve_with_factor(ws.L, y);
  out.nlml = 0.5 * y.dot(alpha) + 0.5 * core::log_det_from_factor(ws.L) + 0.5 * static_cast<double>(n) * kLog2Pi;
  out.ok = std::isfinite(out.nlml);
  if (!gradient || !out.ok) return out;

  // d nlml / d theta = 1/2 tr(W dK/dtheta), W = (K + sn^2 I)^-1 - alpha alpha', G = W .* K.
  const double trace_w = core::nlml_gradient_sums(ws.L, ws.K, alpha, ws.Xs, ws.W, ws.GX);
  const auto g = ws.GX.col(D);
  out.dnlml.resize(D + 2);
  // dK/dlog l_d = K .* (xs_id - xs_jd)^2; sum_ij G_ij (a_i - a_j)^2 = 2 sum_i a_i^2 g_i - 2 a'Ga.
  for (Eigen::Index d = 0; d < D; ++d) {
    const auto a = ws.Xs.col(d);
    out.dnlml(d) = a.cwiseAbs2().dot(g) - a.dot(ws.GX.col(d));
  }
  out.dnlml(D) = g.sum();                                 // dK/dlog sf = 2K
  out.dnlml(D + 1) = std::exp(2.0 * h(D + 1)) * trace_w;  // d/dlog sn = 2 sn^2 I
  out.ok = out.dnlml.allFinite();
  return out;
}

FullGpFactor full_gp_factorise(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& h,
                               const JitterPolicy* jitter) {
  FullGpWorkspace ws;
  const CholeskyOutcome chol = factorise(X, h, jitter, ws);
  FullGpFactor out;
  out.jitter = chol.jitter;
  out.failures = chol.failures;
  if (!chol.ok) return out;
  out.beta = core::solve_with_factor(ws.L, y);
  core::inverse_from_factor(ws.L, out.iK);
  out.ok = out.beta.allFinite() && out.iK.allFinite();
  return out;
}

}  // namespace safepilco::gp::detail
