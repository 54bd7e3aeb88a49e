// A direct, unoptimised transcription of the gp0 moment-matching formulas (algorithm.md section
// 3.4), used only to check that a GpPosterior built here reproduces MATLAB gp0/gp1 outputs. The
// production implementation (and its derivatives) lives in safepilco::core.
#ifndef SAFEPILCO_TESTS_GP_MOMENT_MATCH_REFERENCE_H_
#define SAFEPILCO_TESTS_GP_MOMENT_MATCH_REFERENCE_H_

#include <Eigen/Dense>
#include <cmath>

#include "safepilco/core/gp_posterior.h"

namespace safepilco::gp::testing {

struct Moments {
  Eigen::VectorXd M;  // E
  Eigen::MatrixXd S;  // E x E
  Eigen::MatrixXd V;  // D x E
};

inline Moments gp0_moments(const core::GpPosterior& gp, const Eigen::VectorXd& m,
                           const Eigen::MatrixXd& s) {
  const Eigen::Index n = gp.size();
  const Eigen::Index D = gp.input_dim();
  const Eigen::Index E = gp.output_dim();
  const Eigen::MatrixXd nu = gp.inputs.rowwise() - m.transpose();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(D, D);
  Moments out{Eigen::VectorXd(E), Eigen::MatrixXd(E, E), Eigen::MatrixXd(D, E)};
  Eigen::MatrixXd inv_lambda(D, E);
  Eigen::VectorXd sf2(E);
  for (Eigen::Index a = 0; a < E; ++a) {
    inv_lambda.col(a) = (-2.0 * gp.hyp.col(a).head(D)).array().exp();
    sf2(a) = std::exp(2.0 * gp.hyp(D, a));
    const Eigen::MatrixXd A = (s + inv_lambda.col(a).cwiseInverse().asDiagonal().toDenseMatrix()).inverse();
    const double c = sf2(a) / std::sqrt((s * inv_lambda.col(a).asDiagonal() + I).determinant());
    Eigen::VectorXd q(n);
    for (Eigen::Index i = 0; i < n; ++i) q(i) = std::exp(-0.5 * nu.row(i) * A * nu.row(i).transpose());
    const Eigen::VectorXd bq = gp.beta.col(a).cwiseProduct(q);
    out.M(a) = c * bq.sum();
    out.V.col(a) = c * A * nu.transpose() * bq;
  }
  for (Eigen::Index a = 0; a < E; ++a) {
    for (Eigen::Index b = 0; b <= a; ++b) {
      const Eigen::MatrixXd R = s * (inv_lambda.col(a) + inv_lambda.col(b)).asDiagonal() + I;
      const Eigen::MatrixXd Rinv_s = R.inverse() * s;
      Eigen::MatrixXd L(n, n);
      for (Eigen::Index i = 0; i < n; ++i) {
        const Eigen::VectorXd za = inv_lambda.col(a).cwiseProduct(nu.row(i).transpose());
        const double ka = std::log(sf2(a)) - 0.5 * nu.row(i).cwiseAbs2().dot(inv_lambda.col(a));
        for (Eigen::Index j = 0; j < n; ++j) {
          const Eigen::VectorXd z = za + inv_lambda.col(b).cwiseProduct(nu.row(j).transpose());
          const double kb = std::log(sf2(b)) - 0.5 * nu.row(j).cwiseAbs2().dot(inv_lambda.col(b));
          L(i, j) = std::exp(ka + kb + 0.5 * z.dot(Rinv_s * z));
        }
      }
      double v = gp.beta.col(a).dot(L * gp.beta.col(b));
      if (a == b) v -= (gp.iK[static_cast<std::size_t>(a)].cwiseProduct(L)).sum();
      v /= std::sqrt(R.determinant());
      if (a == b) v += sf2(a);
      out.S(a, b) = out.S(b, a) = v - out.M(a) * out.M(b);
    }
  }
  out.M += gp.target_offset;
  return out;
}

}  // namespace safepilco::gp::testing

#endif  // SAFEPILCO_TESTS_GP_MOMENT_MATCH_REFERENCE_H_
