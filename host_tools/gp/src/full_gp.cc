#include "full_gp.h"

#include <cmath>

#include "cholesky.h"
#include "kernel.h"

namespace safepilco::gp::detail {
namespace {

constexpr double kLog2Pi = 1.8378770664093454835606594728112;

struct Factorised {
  Eigen::MatrixXd Xs;  // scaled inputs
  Eigen::MatrixXd K;   // noise-free kernel matrix
  JitteredCholesky chol;
  double sn2 = 0;
};

Factorised factorise(const Eigen::MatrixXd& X, const Eigen::VectorXd& h,
                     const JitterPolicy* jitter) {
  const Eigen::Index D = X.cols();
  Factorised f;
  f.Xs = scale_inputs(X, h.head(D));
  f.K = se_kernel(f.Xs, f.Xs, std::exp(2.0 * h(D)));
  f.sn2 = std::exp(2.0 * h(D + 1));
  Eigen::MatrixXd A = f.K;
  A.diagonal().array() += f.sn2;
  f.chol = jitter ? cholesky_with_jitter(A, *jitter) : cholesky_exact(A);
  return f;
}

}  // namespace

Eigen::MatrixXd inverse_from_cholesky(const Eigen::LLT<Eigen::MatrixXd>& llt) {
  const Eigen::Index n = llt.rows();
  Eigen::MatrixXd Linv = Eigen::MatrixXd::Identity(n, n);
  llt.matrixL().solveInPlace(Linv);
  Eigen::MatrixXd inv = Eigen::MatrixXd::Zero(n, n);
  inv.selfadjointView<Eigen::Lower>().rankUpdate(Linv.transpose());
  inv.triangularView<Eigen::StrictlyUpper>() = inv.transpose();
  return inv;
}

FullGpEval full_gp_nlml(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                        const Eigen::VectorXd& h, const JitterPolicy* jitter, bool gradient) {
  const Eigen::Index n = X.rows();
  const Eigen::Index D = X.cols();
  Factorised f = factorise(X, h, jitter);
  FullGpEval out;
  out.jitter = f.chol.jitter;
  out.failures = f.chol.failures;
  if (!f.chol.ok) return out;
  const Eigen::VectorXd alpha = f.chol.llt.solve(y);
  out.nlml = 0.5 * y.dot(alpha) + 0.5 * log_det(f.chol.llt) + 0.5 * static_cast<double>(n) * kLog2Pi;
  out.ok = std::isfinite(out.nlml);
  if (!gradient || !out.ok) return out;

  // d nlml / d theta = 1/2 tr(W dK/dtheta), W = (K + sn^2 I)^-1 - alpha alpha'.
  Eigen::MatrixXd W = inverse_from_cholesky(f.chol.llt);
  const double trace_inv = W.trace();
  W.noalias() -= alpha * alpha.transpose();
  const Eigen::MatrixXd G = W.cwiseProduct(f.K);
  const Eigen::VectorXd g = G.rowwise().sum();
  const Eigen::MatrixXd GX = G * f.Xs;
  out.dnlml.resize(D + 2);
  // dK/dlog l_d = K .* (xs_id - xs_jd)^2; sum_ij G_ij (a_i - a_j)^2 = 2 sum_i a_i^2 g_i - 2 a'Ga.
  for (Eigen::Index d = 0; d < D; ++d) {
    const auto a = f.Xs.col(d);
    out.dnlml(d) = a.cwiseAbs2().dot(g) - a.dot(GX.col(d));
  }
  out.dnlml(D) = g.sum();                                             // dK/dlog sf = 2K
  out.dnlml(D + 1) = f.sn2 * (trace_inv - alpha.squaredNorm());       // d/dlog sn = 2 sn^2 I
  out.ok = out.dnlml.allFinite();
  return out;
}

FullGpFactor full_gp_factorise(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                               const Eigen::VectorXd& h, const JitterPolicy* jitter) {
  Factorised f = factorise(X, h, jitter);
  FullGpFactor out;
  out.jitter = f.chol.jitter;
  out.failures = f.chol.failures;
  if (!f.chol.ok) return out;
  out.beta = f.chol.llt.solve(y);
  out.iK = inverse_from_cholesky(f.chol.llt);
  out.ok = out.beta.allFinite() && out.iK.allFinite();
  return out;
}

}  // namespace safepilco::gp::detail
