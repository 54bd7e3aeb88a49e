#include "safepilco/core/gp_factorisation.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace safepilco::core {

Eigen::MatrixXd se_kernel(const Eigen::MatrixXd& x, const Eigen::VectorXd& hyp_column) {
  const Eigen::Index D = x.cols();
  const Eigen::VectorXd il = (-hyp_column.head(D)).array().exp().matrix();
  const Eigen::MatrixXd xs = x * il.asDiagonal();
  const Eigen::VectorXd sq = xs.rowwise().squaredNorm();
  Eigen::MatrixXd maha = -2.0 * xs * xs.transpose();
  maha.colwise() += sq;
  maha.rowwise() += sq.transpose();
  return (2.0 * hyp_column(D) - 0.5 * maha.array()).exp().matrix();
}

GpPosterior full_gp_posterior(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                              const Eigen::MatrixXd& hyp) {
  const Eigen::Index n = inputs.rows(), D = inputs.cols(), E = targets.cols();
  if (targets.rows() != n || hyp.rows() != D + 2 || hyp.cols() != E) {
    throw std::invalid_argument("full_gp_posterior: inputs n x D, targets n x E, hyp (D+2) x E");
  }
  GpPosterior gp;
  gp.inputs = inputs;
  gp.hyp = hyp;
  gp.beta.resize(n, E);
  gp.iK.resize(static_cast<size_t>(E));
  gp.target_offset = Eigen::VectorXd::Zero(E);
  for (Eigen::Index a = 0; a < E; ++a) {
    Eigen::MatrixXd K = se_kernel(inputs, hyp.col(a));
    K.diagonal().array() += std::exp(2.0 * hyp(D + 1, a));
    const Eigen::LLT<Eigen::MatrixXd> llt(K);
    if (llt.info() != Eigen::Success) {
      throw std::runtime_error("full_gp_posterior: K + sn^2 I is not positive definite for output " +
                               std::to_string(a));
    }
    gp.iK[static_cast<size_t>(a)] = llt.solve(Eigen::MatrixXd::Identity(n, n));
    gp.beta.col(a) = llt.solve(targets.col(a));
  }
  return gp;
}

void full_gp_beta_backward(const GpPosterior& gp, const Eigen::MatrixXd& d_beta, Eigen::Ref<Eigen::MatrixXd> d_inputs,
                           Eigen::Ref<Eigen::MatrixXd> d_targets, Eigen::Ref<Eigen::MatrixXd> d_hyp) {
  const Eigen::Index D = gp.input_dim(), E = gp.output_dim();
  const Eigen::MatrixXd& x = gp.inputs;
  for (Eigen::Index a = 0; a < E; ++a) {
    if (d_beta.col(a).isZero(0.0)) continue;
    const Eigen::MatrixXd& iK = gp.iK[static_cast<size_t>(a)];
    const Eigen::VectorXd alpha = iK * d_beta.col(a);
    d_targets.col(a) += alpha;
    // dK = -(alpha beta' + beta alpha') / 2 (symmetric), H = dK .* K.
    const Eigen::MatrixXd K = se_kernel(x, gp.hyp.col(a));
    const Eigen::MatrixXd H =
        (-0.5 * (alpha * gp.beta.col(a).transpose() + gp.beta.col(a) * alpha.transpose())).cwiseProduct(K);
    d_hyp(D + 1, a) += -2.0 * std::exp(2.0 * gp.hyp(D + 1, a)) * alpha.dot(gp.beta.col(a));
    d_hyp(D, a) += 2.0 * H.sum();
    const Eigen::VectorXd h1 = H.rowwise().sum();
    const Eigen::MatrixXd Hx = H * x;
    const Eigen::VectorXd il2 = (-2.0 * gp.hyp.col(a).head(D)).array().exp().matrix();
    for (Eigen::Index d = 0; d < D; ++d) {
      const double quad = 2.0 * (x.col(d).cwiseAbs2().dot(h1) - x.col(d).dot(Hx.col(d)));
      d_hyp(d, a) += il2(d) * quad;
    }
    d_inputs -= 2.0 * (h1.asDiagonal() * x - Hx) * il2.asDiagonal();
  }
}

}  // namespace safepilco::core
