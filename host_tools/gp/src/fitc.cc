#include "fitc.h"

#include <cmath>

#include "jitter.h"
#include "safepilco/core/gp_factorisation.h"

namespace safepilco::gp::detail {
namespace {

constexpr double kLog2Pi = 1.8378770664093454835606594728112;

// Shared part of the likelihood and the factorisation. With Lmm Lmm' = K_mm + ridge I,
// V0 = Lmm^-1 K_mn, lambda = sf^2 - diag(V0'V0) + sn^2, s = lambda^-1/2, V = V0 diag(s) and
// La La' = I + V V':
//   C^-1 = diag(s) (I - V'(La La')^-1 V) diag(s),   log|C| = log|La La'| + sum log lambda.
struct FitcCore {
  CholeskyOutcome chol_mm;
  Eigen::VectorXd lambda, s;
  Eigen::VectorXd y_s, c;  // s .* y, La^-1 V y_s
  double sf2 = 0, sn2 = 0;
  bool ok = false;
};

FitcCore fitc_core(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::MatrixXd& Z,
                   const Eigen::VectorXd& h, double ridge, const JitterPolicy* jitter, FitcWorkspace& ws) {
  const Eigen::Index D = X.cols();
  const Eigen::Index M = Z.rows();
  FitcCore f;
  f.sf2 = std::exp(2.0 * h(D));
  f.sn2 = std::exp(2.0 * h(D + 1));
  core::scale_inputs(X, h.head(D), ws.Xs);
  core::scale_inputs(Z, h.head(D), ws.Zs);
  core::se_kernel(ws.Zs, ws.Zs, f.sf2, ws.Kmm);
  f.chol_mm = jittered_cholesky(ws.Kmm, ridge, jitter, ws.Lmm);
  if (!f.chol_mm.ok) return f;
  core::se_kernel(ws.Zs, ws.Xs, f.sf2, ws.Kmn);
  ws.V0 = ws.Kmn;
  ws.Lmm.triangularView<Eigen::Lower>().solveInPlace(ws.V0);
  f.lambda = (f.sf2 - ws.V0.colwise().squaredNorm().array()).max(0.0).transpose() + f.sn2;
  f.s = f.lambda.array().rsqrt();
  ws.V.resize(M, X.rows());
  ws.V.noalias() = ws.V0 * f.s.asDiagonal();
  ws.VVt.setZero(M, M);
  ws.VVt.selfadjointView<Eigen::Lower>().rankUpdate(ws.V);
  if (!core::shifted_cholesky(ws.VVt, 1.0, ws.La)) return f;
  f.y_s = f.s.cwiseProduct(y);
  f.c = ws.La.triangularView<Eigen::Lower>().solve(ws.V * f.y_s);
  f.ok = f.c.allFinite();
  return f;
}

}  // namespace

FitcEval fitc_nlml(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::MatrixXd& Z,
                   const Eigen::VectorXd& h, double ridge, const JitterPolicy* jitter, bool gradient,
                   bool gradient_inducing, FitcWorkspace& ws) {
  const Eigen::Index n = X.rows();
  const Eigen::Index D = X.cols();
  const FitcCore f = fitc_core(X, y, Z, h, ridge, jitter, ws);
  FitcEval out;
  out.jitter = f.chol_mm.jitter;
  out.failures = f.chol_mm.failures;
  if (!f.ok) return out;
  out.nlml = 0.5 * (f.y_s.squaredNorm() - f.c.squaredNorm()) + 0.5 * core::log_det_from_factor(ws.La) +
             0.5 * f.lambda.array().log().sum() + 0.5 * static_cast<double>(n) * kLog2Pi;
  out.ok = std::isfinite(out.nlml);
  if (!gradient || !out.ok) return out;

  // d nlml = tr(P dK_nm) - 1/2 tr(S dK_mm) + 1/2 w'(dk_nn + dsn^2 1), with B = K_mm^-1 K_mn,
  // W = C^-1 - alpha alpha', w = diag W, P = B (W - diag w), S = P B'. In factor form
  //   P = Lmm^-T [ (La La')^-1 V diag(s) - (V0 alpha) alpha' - V0 diag(w) ],  B' = V0' Lmm^-1.
  auto La = ws.La.triangularView<Eigen::Lower>();
  Eigen::MatrixXd& U = ws.V;  // V is overwritten: U = La^-1 V, then (La La')^-1 V, then P
  La.solveInPlace(U);
  const Eigen::VectorXd alpha = f.s.cwiseProduct(f.y_s - U.transpose() * f.c);
  const Eigen::VectorXd w =
      (f.s.array().square() * (1.0 - U.colwise().squaredNorm().transpose().array()) - alpha.array().square()).matrix();
  La.transpose().solveInPlace(U);
  U.array().rowwise() *= f.s.transpose().array();
  U.noalias() -= (ws.V0 * alpha) * alpha.transpose();
  U.noalias() -= ws.V0 * w.asDiagonal();
  auto Lmm = ws.Lmm.triangularView<Eigen::Lower>();
  Lmm.transpose().solveInPlace(U);  // U = P
  ws.S.resize(Z.rows(), Z.rows());
  ws.S.noalias() = U * ws.V0.transpose();
  Lmm.solveInPlace<Eigen::OnTheRight>(ws.S);  // S = P V0' Lmm^-1 = P B'
  ws.S = 0.5 * (ws.S + ws.S.transpose()).eval();
  ws.Kmn.array() *= U.array();     // R = P .* K_mn
  ws.S.array() *= ws.Kmm.array();  // T = S .* K_mm (no ridge)
  const Eigen::MatrixXd& R = ws.Kmn;
  const Eigen::MatrixXd& T = ws.S;
  const Eigen::VectorXd r = R.rowwise().sum();
  const Eigen::VectorXd rc = R.colwise().sum().transpose();
  const Eigen::VectorXd t = T.rowwise().sum();
  ws.RX.resize(Z.rows(), D);
  ws.RX.noalias() = R * ws.Xs;
  ws.TZ.resize(Z.rows(), D);
  ws.TZ.noalias() = T * ws.Zs;

  out.dnlml_dh.resize(D + 2);
  for (Eigen::Index d = 0; d < D; ++d) {
    const auto z = ws.Zs.col(d);
    const auto x = ws.Xs.col(d);
    const double cross = z.cwiseAbs2().dot(r) - 2.0 * z.dot(ws.RX.col(d)) + x.cwiseAbs2().dot(rc);
    const double inducing = 2.0 * z.cwiseAbs2().dot(t) - 2.0 * z.dot(ws.TZ.col(d));
    out.dnlml_dh(d) = cross - 0.5 * inducing;
  }
  out.dnlml_dh(D) = 2.0 * R.sum() - T.sum() + f.sf2 * w.sum();
  out.dnlml_dh(D + 1) = f.sn2 * w.sum();
  out.ok = out.dnlml_dh.allFinite();
  if (gradient_inducing) {
    const Eigen::VectorXd inv_l = (-h.head(D).array()).exp();
    out.dnlml_dZ = ((ws.RX - r.asDiagonal() * ws.Zs) - (ws.TZ - t.asDiagonal() * ws.Zs)) * inv_l.asDiagonal();
    out.ok = out.ok && out.dnlml_dZ.allFinite();
  }
  return out;
}

FitcFactor fitc_factorise(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::MatrixXd& Z,
                          const Eigen::VectorXd& h, double ridge, const JitterPolicy* jitter) {
  FitcWorkspace ws;
  const FitcCore f = fitc_core(X, y, Z, h, ridge, jitter, ws);
  FitcFactor out;
  out.jitter = f.chol_mm.jitter;
  out.failures = f.chol_mm.failures;
  if (!f.ok) return out;
  out.beta = ws.La.triangularView<Eigen::Lower>().transpose().solve(f.c);
  ws.Lmm.triangularView<Eigen::Lower>().transpose().solveInPlace(out.beta);
  // iK = K_mm^-1 - (Lmm La La' Lmm')^-1, with (La^-1 Lmm^-1)'(La^-1 Lmm^-1) the second term.
  Eigen::MatrixXd kmm_inv;
  core::inverse_from_factor(ws.Lmm, kmm_inv);  // ws.Lmm now holds Lmm^-1
  ws.La.triangularView<Eigen::Lower>().solveInPlace(ws.Lmm);
  out.iK = kmm_inv;
  out.iK.noalias() -= ws.Lmm.transpose() * ws.Lmm;
  out.ok = out.beta.allFinite() && out.iK.allFinite();
  return out;
}

}  // namespace safepilco::gp::detail
