#include "fitc.h"

#include <cmath>

#include "cholesky.h"
#include "kernel.h"

namespace safepilco::gp::detail {
namespace {

constexpr double kLog2Pi = 1.8378770664093454835606594728112;

// Shared part of the likelihood and the factorisation. With L L' = K_mm, V0 = L^-1 K_mn,
// lambda = sf^2 - diag(V0'V0) + sn^2, s = lambda^-1/2 and V = V0 diag(s):
//   C^-1 = diag(s) (I - V'(I + VV')^-1 V) diag(s),   log|C| = log|I + VV'| + sum log lambda.
struct FitcCore {
  Eigen::MatrixXd Xs, Zs;
  Eigen::MatrixXd Kmm_free;  // k(Z, Z) without ridge or jitter
  Eigen::MatrixXd Kmn;
  JitteredCholesky chol_mm;
  Eigen::MatrixXd V0, V;
  Eigen::VectorXd lambda, s;
  Eigen::LLT<Eigen::MatrixXd> chol_a;  // I + V V'
  Eigen::VectorXd y_s, c;              // s .* y, chol_a^-1 V y_s
  double sf2 = 0, sn2 = 0;
  bool ok = false;
};

FitcCore fitc_core(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::MatrixXd& Z,
                   const Eigen::VectorXd& h, double ridge, const JitterPolicy* jitter) {
  const Eigen::Index D = X.cols();
  const Eigen::Index M = Z.rows();
  FitcCore f;
  f.sf2 = std::exp(2.0 * h(D));
  f.sn2 = std::exp(2.0 * h(D + 1));
  f.Xs = scale_inputs(X, h.head(D));
  f.Zs = scale_inputs(Z, h.head(D));
  f.Kmm_free = se_kernel(f.Zs, f.Zs, f.sf2);
  Eigen::MatrixXd Kmm = f.Kmm_free;
  Kmm.diagonal().array() += ridge;
  f.chol_mm = jitter ? cholesky_with_jitter(Kmm, *jitter) : cholesky_exact(Kmm);
  if (!f.chol_mm.ok) return f;
  f.Kmn = se_kernel(f.Zs, f.Xs, f.sf2);
  f.V0 = f.chol_mm.llt.matrixL().solve(f.Kmn);
  f.lambda = (f.sf2 - f.V0.colwise().squaredNorm().array()).max(0.0).transpose() + f.sn2;
  f.s = f.lambda.array().rsqrt();
  f.V = f.V0 * f.s.asDiagonal();
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(M, M);
  A.selfadjointView<Eigen::Lower>().rankUpdate(f.V);
  f.chol_a.compute(A);
  if (f.chol_a.info() != Eigen::Success) return f;
  f.y_s = f.s.cwiseProduct(y);
  f.c = f.chol_a.matrixL().solve(f.V * f.y_s);
  f.ok = f.c.allFinite();
  return f;
}

}  // namespace

FitcEval fitc_nlml(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::MatrixXd& Z,
                   const Eigen::VectorXd& h, double ridge, const JitterPolicy* jitter,
                   bool gradient, bool gradient_inducing) {
  const Eigen::Index n = X.rows();
  const Eigen::Index D = X.cols();
  FitcCore f = fitc_core(X, y, Z, h, ridge, jitter);
  FitcEval out;
  out.jitter = f.chol_mm.jitter;
  out.failures = f.chol_mm.failures;
  if (!f.ok) return out;
  out.nlml = 0.5 * (f.y_s.squaredNorm() - f.c.squaredNorm()) + 0.5 * log_det(f.chol_a) +
             0.5 * f.lambda.array().log().sum() + 0.5 * static_cast<double>(n) * kLog2Pi;
  out.ok = std::isfinite(out.nlml);
  if (!gradient || !out.ok) return out;

  // d nlml = tr(P dK_nm) - 1/2 tr(S dK_mm) + 1/2 w'(dk_nn + dsn^2 1), with B = K_mm^-1 K_mn,
  // W = C^-1 - alpha alpha', w = diag W, P = B (W - diag w), S = P B'.
  const Eigen::MatrixXd U = f.chol_a.matrixL().solve(f.V);
  const Eigen::VectorXd q = f.chol_a.matrixU().solve(f.c);
  const Eigen::VectorXd alpha = f.s.cwiseProduct(f.y_s - f.V.transpose() * q);
  const Eigen::VectorXd w = (f.s.array().square() * (1.0 - U.colwise().squaredNorm().transpose().array()) -
                             alpha.array().square())
                                .matrix();
  const Eigen::MatrixXd B = f.chol_mm.llt.matrixU().solve(f.V0);
  Eigen::MatrixXd P = U * f.s.asDiagonal();  // becomes B C^-1 = L^-T La^-T U diag(s)
  f.chol_a.matrixU().solveInPlace(P);
  f.chol_mm.llt.matrixU().solveInPlace(P);
  P.noalias() -= (B * alpha) * alpha.transpose();
  P.noalias() -= B * w.asDiagonal();
  const Eigen::MatrixXd S = P * B.transpose();
  const Eigen::MatrixXd R = P.cwiseProduct(f.Kmn);
  const Eigen::MatrixXd T = S.cwiseProduct(f.Kmm_free);
  const Eigen::VectorXd r = R.rowwise().sum();
  const Eigen::VectorXd rc = R.colwise().sum().transpose();
  const Eigen::VectorXd t = T.rowwise().sum();
  const Eigen::MatrixXd RX = R * f.Xs;
  const Eigen::MatrixXd TZ = T * f.Zs;

  out.dnlml_dh.resize(D + 2);
  for (Eigen::Index d = 0; d < D; ++d) {
    const auto z = f.Zs.col(d);
    const auto x = f.Xs.col(d);
    const double cross = z.cwiseAbs2().dot(r) - 2.0 * z.dot(RX.col(d)) + x.cwiseAbs2().dot(rc);
    const double inducing = 2.0 * z.cwiseAbs2().dot(t) - 2.0 * z.dot(TZ.col(d));
    out.dnlml_dh(d) = cross - 0.5 * inducing;
  }
  out.dnlml_dh(D) = 2.0 * R.sum() - T.sum() + f.sf2 * w.sum();
  out.dnlml_dh(D + 1) = f.sn2 * w.sum();
  out.ok = out.dnlml_dh.allFinite();
  if (gradient_inducing) {
    const Eigen::VectorXd inv_l = (-h.head(D).array()).exp();
    out.dnlml_dZ = ((RX - r.asDiagonal() * f.Zs) - (TZ - t.asDiagonal() * f.Zs)) * inv_l.asDiagonal();
    out.ok = out.ok && out.dnlml_dZ.allFinite();
  }
  return out;
}

FitcFactor fitc_factorise(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                          const Eigen::MatrixXd& Z, const Eigen::VectorXd& h, double ridge,
                          const JitterPolicy* jitter) {
  const Eigen::Index M = Z.rows();
  FitcCore f = fitc_core(X, y, Z, h, ridge, jitter);
  FitcFactor out;
  out.jitter = f.chol_mm.jitter;
  out.failures = f.chol_mm.failures;
  if (!f.ok) return out;
  out.beta = f.chol_a.matrixU().solve(f.c);
  f.chol_mm.llt.matrixU().solveInPlace(out.beta);
  Eigen::MatrixXd Linv = Eigen::MatrixXd::Identity(M, M);
  f.chol_mm.llt.matrixL().solveInPlace(Linv);
  const Eigen::MatrixXd Ainv_half = f.chol_a.matrixL().solve(Linv);  // La^-1 L^-1
  out.iK = Linv.transpose() * Linv - Ainv_half.transpose() * Ainv_half;
  out.ok = out.beta.allFinite() && out.iK.allFinite();
  return out;
}

}  // namespace safepilco::gp::detail
