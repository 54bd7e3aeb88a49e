#include "moment_matching_pair.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace safepilco::core {

namespace {
constexpr Eigen::Index kRowBlock = 32;  // rows of L per block: 32 x n doubles stay in L2
}  // namespace

void setup_pair(const GpMomentTape& tape, Eigen::Index a, Eigen::Index b, GpMomentTape::Pair* pair) {
  const Eigen::Index D = tape.s.rows();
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

void pair_forward(const GpPosterior& gp, const GpMomentTape& tape, Eigen::Index a, Eigen::Index b,
                  bool full, bool gradient, bool model, PairWorkspace* ws, GpMomentTape::Pair* pr) {
  const Eigen::Index n = gp.size();
  const Eigen::MatrixXd& ii = tape.scaled_nu[static_cast<size_t>(a)];  // nu Lambda_a^-1
  const Eigen::MatrixXd& ij = tape.scaled_nu[static_cast<size_t>(b)];
  const Eigen::MatrixXd Q = 0.5 * pr->Xi;
  // exponent(i, j) = k_a(i) + k_b(j) + z' Q z, z = ii_i + ij_j, expanded.
  ws->iiQ2.noalias() = 2.0 * ii * Q;
  ws->ea = tape.log_k.col(a) + 0.5 * ws->iiQ2.cwiseProduct(ii).rowwise().sum();
  ws->eb = tape.log_k.col(b) + (ij * Q).cwiseProduct(ij).rowwise().sum();
  const auto beta_a = gp.beta.col(a), beta_b = gp.beta.col(b);
  const bool trace = full && a == b;
  if (gradient) {
    ws->r.resize(n);
    ws->c = Eigen::VectorXd::Zero(n);
    ws->P1.resize(n, ij.cols());
  }
  if (model) {
    ws->P2 = Eigen::MatrixXd::Zero(n, ii.cols());
    ws->Lb.resize(n);
    ws->La = Eigen::VectorXd::Zero(n);
  }
  double sum = 0.0;
  for (Eigen::Index i0 = 0; i0 < n; i0 += kRowBlock) {
    const Eigen::Index B = std::min(kRowBlock, n - i0);
    ws->L.resize(B, n);
    ws->L.noalias() = ws->iiQ2.middleRows(i0, B) * ij.transpose();
    ws->L.colwise() += ws->ea.segment(i0, B);
    ws->L.rowwise() += ws->eb.transpose();
    ws->L = ws->L.array().exp().matrix();
    ws->G = (ws->L.array().colwise() * beta_a.segment(i0, B).array()).rowwise() * beta_b.transpose().array();
    if (trace) ws->G -= gp.iK[static_cast<size_t>(a)].middleRows(i0, B).cwiseProduct(ws->L);
    sum += ws->G.sum();
    if (gradient) {
      ws->r.segment(i0, B) = ws->G.rowwise().sum();
      ws->c += ws->G.colwise().sum().transpose();
      ws->P1.middleRows(i0, B).noalias() = ws->G * ij;
    }
    if (model) {
      ws->P2.noalias() += ws->G.transpose() * ii.middleRows(i0, B);
      ws->Lb.segment(i0, B).noalias() = ws->L * beta_b;
      ws->La.noalias() += ws->L.transpose() * beta_a.segment(i0, B);
    }
  }
  pr->sum = sum;
  if (!gradient) return;

  // Unit adjoint of t * sum: Gamma = t G is the adjoint of the exponent.
  const double t = pr->t;
  const auto& nu = tape.nu;
  const Eigen::VectorXd r = t * ws->r, cc = t * ws->c;
  const Eigen::MatrixXd P1 = t * ws->P1;
  const Eigen::MatrixXd cross = ii.transpose() * P1;
  const Eigen::MatrixXd dQ = ii.transpose() * r.asDiagonal() * ii + ij.transpose() * cc.asDiagonal() * ij +
                             cross + cross.transpose();
  const Eigen::VectorXd ila = tape.inv_lambda.col(a), ilb = tape.inv_lambda.col(b);
  const Eigen::VectorXd g = 2.0 * Q * (ii.transpose() * r + ij.transpose() * cc);
  GpMomentTape::PairGradient& u = pr->unit;
  u.dnu_sum = ila.cwiseProduct(g) + ilb.cwiseProduct(g) - ila.cwiseProduct(nu.transpose() * r) -
              ilb.cwiseProduct(nu.transpose() * cc);
  // Xi = R^-1 s, t = det(R)^-1/2, R = s P + I.
  const Eigen::MatrixXd dXi = 0.5 * dQ;
  const Eigen::MatrixXd RinvT = pr->Rinv.transpose();
  u.ds = RinvT * dXi;
  const Eigen::MatrixXd dR = -RinvT * dXi * pr->Xi - (0.5 * sum * t) * RinvT;
  u.ds += dR * (ila + ilb).asDiagonal();
  if (!model) return;
  const Eigen::VectorXd dP = tape.s.cwiseProduct(dR).colwise().sum().transpose();
  const Eigen::MatrixXd dii = 2.0 * (r.asDiagonal() * ii + P1) * Q;
  const Eigen::MatrixXd dij = 2.0 * (cc.asDiagonal() * ij + t * ws->P2) * Q;
  u.dnu = dii * ila.asDiagonal() + dij * ilb.asDiagonal() - r.asDiagonal() * nu * ila.asDiagonal() -
          cc.asDiagonal() * nu * ilb.asDiagonal();
  const Eigen::MatrixXd nu2 = nu.cwiseProduct(nu);
  u.dinv_lambda_a = nu.cwiseProduct(dii).colwise().sum().transpose() - 0.5 * nu2.transpose() * r + dP;
  u.dinv_lambda_b = nu.cwiseProduct(dij).colwise().sum().transpose() - 0.5 * nu2.transpose() * cc + dP;
  u.dlogsf_a = 2.0 * r.sum();
  u.dlogsf_b = 2.0 * cc.sum();
  u.dbeta_a = t * ws->Lb;
  u.dbeta_b = t * ws->La;
}

}  // namespace safepilco::core
