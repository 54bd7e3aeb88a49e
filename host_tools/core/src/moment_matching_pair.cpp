#include "moment_matching_pair.h"

#include <cmath>
#include <stdexcept>

namespace safepilco::core {

void setup_pair(const GpPosterior& gp, const GpMomentTape& tape, Eigen::Index a, Eigen::Index b,
                GpMomentTape::Pair* pair) {
  const Eigen::Index D = gp.input_dim();
  const Eigen::VectorXd P = tape.inv_lambda.col(a) + tape.inv_lambda.col(b);
  const Eigen::MatrixXd R = tape.s * P.asDiagonal() + Eigen::MatrixXd::Identity(D, D);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(R);
  const double det = lu.determinant();
  if (!(det > 0.0)) {
    throw std::runtime_error("gp moment matching: det(R) <= 0 (input covariance not PSD?)");
  }
  pair->Rinv = lu.inverse();
  const Eigen::MatrixXd Xi = pair->Rinv * tape.s;
  pair->Xi = 0.5 * (Xi + Xi.transpose());
  pair->t = 1.0 / std::sqrt(det);
}

void fill_pair_exponential(const GpPosterior& gp, const GpMomentTape& tape, Eigen::Index a,
                           Eigen::Index b, const GpMomentTape::Pair& pair, PairWorkspace* ws) {
  const Eigen::Index D = gp.input_dim();
  const auto& nu = tape.nu;
  ws->ii = nu * tape.inv_lambda.col(a).asDiagonal();
  ws->ij = nu * tape.inv_lambda.col(b).asDiagonal();
  const Eigen::MatrixXd nu2 = nu.cwiseProduct(nu);
  ws->ka = (2.0 * gp.hyp(D, a)) - 0.5 * (nu2 * tape.inv_lambda.col(a)).array();
  ws->kb = (2.0 * gp.hyp(D, b)) - 0.5 * (nu2 * tape.inv_lambda.col(b)).array();
  const Eigen::MatrixXd iiQ = ws->ii * (0.5 * pair.Xi);
  const Eigen::MatrixXd ijQ = ws->ij * (0.5 * pair.Xi);
  const Eigen::VectorXd ea = ws->ka + iiQ.cwiseProduct(ws->ii).rowwise().sum();
  const Eigen::VectorXd eb = ws->kb + ijQ.cwiseProduct(ws->ij).rowwise().sum();
  ws->L.resize(nu.rows(), nu.rows());
  ws->L.noalias() = (2.0 * iiQ) * ws->ij.transpose();
  ws->L.colwise() += ea;
  ws->L.rowwise() += eb.transpose();
  ws->L = ws->L.array().exp().matrix();
}

void pair_backward(const GpPosterior& gp, const GpMomentTape& tape, Eigen::Index a, Eigen::Index b,
                   double omega, bool full, bool want_model, PairWorkspace* ws, PairAdjoint* out) {
  const Eigen::Index D = gp.input_dim();
  const GpMomentTape::Pair& pr = tape.pairs[static_cast<size_t>(a * (a + 1) / 2 + b)];
  const auto& nu = tape.nu;
  fill_pair_exponential(gp, tape, a, b, pr, ws);
  const auto& L = ws->L;
  const Eigen::MatrixXd Q = 0.5 * pr.Xi;
  const double t = pr.t;

  // Gamma = omega t (beta_a beta_b' - delta iK_a) .* L, the adjoint of the exponent.
  Eigen::MatrixXd Gamma = (gp.beta.col(a) * gp.beta.col(b).transpose()).cwiseProduct(L);
  if (full && a == b) Gamma -= gp.iK[static_cast<size_t>(a)].cwiseProduct(L);
  Gamma *= omega * t;
  const double dt = omega * pr.sum;

  const Eigen::VectorXd r = Gamma.rowwise().sum();
  const Eigen::VectorXd cc = Gamma.colwise().sum().transpose();
  ws->P1.noalias() = Gamma * ws->ij;
  Eigen::MatrixXd dQ = ws->ii.transpose() * r.asDiagonal() * ws->ii +
                       ws->ij.transpose() * cc.asDiagonal() * ws->ij;
  const Eigen::MatrixXd cross = ws->ii.transpose() * ws->P1;
  dQ += cross + cross.transpose();

  const Eigen::VectorXd ila = tape.inv_lambda.col(a), ilb = tape.inv_lambda.col(b);
  const Eigen::VectorXd g = 2.0 * Q * (ws->ii.transpose() * r + ws->ij.transpose() * cc);
  out->dnu_sum = ila.cwiseProduct(g) + ilb.cwiseProduct(g) -
                 ila.cwiseProduct(nu.transpose() * r) - ilb.cwiseProduct(nu.transpose() * cc);

  // Xi = R^-1 s, t = det(R)^-1/2, R = s P + I.
  const Eigen::MatrixXd dXi = 0.5 * dQ;
  const Eigen::MatrixXd RinvT = pr.Rinv.transpose();
  out->ds = RinvT * dXi;
  const Eigen::MatrixXd dR = -RinvT * dXi * pr.Xi - (0.5 * dt * t) * RinvT;
  const Eigen::VectorXd P = ila + ilb;
  out->ds += dR * P.asDiagonal();

  if (want_model) {
    const Eigen::VectorXd dP = tape.s.cwiseProduct(dR).colwise().sum().transpose();
    ws->P2.noalias() = Gamma.transpose() * ws->ii;
    const Eigen::MatrixXd dii = 2.0 * (r.asDiagonal() * ws->ii + ws->P1) * Q;
    const Eigen::MatrixXd dij = 2.0 * (cc.asDiagonal() * ws->ij + ws->P2) * Q;
    out->dnu = dii * ila.asDiagonal() + dij * ilb.asDiagonal() -
               r.asDiagonal() * nu * ila.asDiagonal() - cc.asDiagonal() * nu * ilb.asDiagonal();
    const Eigen::MatrixXd nu2 = nu.cwiseProduct(nu);
    out->dinv_lambda_a = nu.cwiseProduct(dii).colwise().sum().transpose() - 0.5 * nu2.transpose() * r + dP;
    out->dinv_lambda_b = nu.cwiseProduct(dij).colwise().sum().transpose() - 0.5 * nu2.transpose() * cc + dP;
    out->dlogsf_a = 2.0 * r.sum();
    out->dlogsf_b = 2.0 * cc.sum();
    if (full && a == b) out->dlogsf_a += 2.0 * std::exp(2.0 * gp.hyp(D, a)) * omega;
    const double s_t = omega * t;
    out->dbeta_a = s_t * (L * gp.beta.col(b));
    out->dbeta_b = s_t * (L.transpose() * gp.beta.col(a));
  }
  out->used = true;
}

}  // namespace safepilco::core
