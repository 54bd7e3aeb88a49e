#include "moment_matching_pair.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "pair_block_kernel.h"

namespace safepilco::core {

namespace {
constexpr Eigen::Index kRowBlock = 8;  // rows of L per block: one AVX-512 vector, 8 x n contiguous doubles
static_assert(kRowBlock % static_cast<Eigen::Index>(kPairRowAlign) == 0, "blocks start on a vector");
static_assert(kRowBlock == static_cast<Eigen::Index>(kPairRowAlign),
              "pair_mirror reads W in blocks of kPairRowAlign rows");
}  // namespace

Eigen::Index padded_rows(Eigen::Index rows) {
  const auto align = static_cast<Eigen::Index>(kPairRowAlign);
  return (rows + align - 1) / align * align;
}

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

Eigen::VectorXd pack_row_blocks(const Eigen::MatrixXd& m) {
  const Eigen::Index n = m.rows();
  Eigen::VectorXd packed = Eigen::VectorXd::Zero(padded_rows(n) * m.cols());
  for (Eigen::Index i0 = 0; i0 < n; i0 += kRowBlock) {
    const Eigen::Index B = std::min(kRowBlock, n - i0), B_pad = padded_rows(B);
    Eigen::Map<Eigen::MatrixXd>(packed.data() + i0 * m.cols(), B_pad, m.cols()).topRows(B) = m.middleRows(i0, B);
  }
  return packed;
}

void pair_forward(const GpPosterior& gp, const GpMomentTape& tape, Eigen::Index a, Eigen::Index b,
                  const double* ik_blocks, bool gradient, bool model, bool symmetric, PairWorkspace* ws,
                  GpMomentTape::Pair* pr) {
  const Eigen::Index n = gp.size();
  const Eigen::Index n_pad = padded_rows(n);
  const Eigen::MatrixXd& ii_pad = tape.scaled_nu[static_cast<size_t>(a)];  // nu Lambda_a^-1, zero rows to n_pad
  const Eigen::MatrixXd& ij_pad = tape.scaled_nu[static_cast<size_t>(b)];
  const auto ii = ii_pad.topRows(n), ij = ij_pad.topRows(n);
  const Eigen::Index D = ii.cols();
  const double inf = std::numeric_limits<double>::infinity();
  // exponent(i, j) = k_a(i) + k_b(j) + z' Q z, z = ii_i + ij_j, Q = Xi / 2, expanded: iiQ2 = ii Xi,
  // ea = k_a + ii Xi ii' / 2, eb = k_b + ij Xi ij' / 2 (pair_row_products, on the padded rows;
  // halving is exact, so these are the bytes of products with Q).
  ws->iiQ2.resize(n_pad, D);
  ws->ea.resize(n_pad);
  ws->eb.resize(n_pad);
  PairRowProductArgs rp;
  rp.rows = static_cast<size_t>(n_pad);
  rp.dims = static_cast<size_t>(D);
  rp.a = ii_pad.data();
  rp.lda = static_cast<size_t>(n_pad);
  rp.m = pr->Xi.data();
  rp.am = ws->iiQ2.data();
  rp.ldam = static_cast<size_t>(n_pad);
  rp.quad = ws->ea.data();
  pair_row_products(rp);
  ws->ea.head(n) = tape.log_k.col(a) + 0.5 * ws->ea.head(n);
  ws->ea.tail(n_pad - n).setConstant(-inf);
  rp.a = ij_pad.data();
  rp.am = nullptr;
  rp.quad = ws->eb.data();
  pair_row_products(rp);
  ws->eb.head(n) = tape.log_k.col(b) + 0.5 * ws->eb.head(n);
  ws->ba.resize(n_pad);
  ws->ba.head(n) = gp.beta.col(a);
  ws->ba.tail(n_pad - n).setZero();
  const auto beta_a = gp.beta.col(a), beta_b = gp.beta.col(b);
  ws->r.resize(n_pad);
  const bool mirror = symmetric && a == b;
  if (gradient) {
    ws->c.resize(n_pad);
    ws->c.tail(n_pad - n).setZero();
    ws->P1.resize(n_pad, D);
    if (!mirror) ws->c_partial = Eigen::VectorXd::Zero(n * static_cast<Eigen::Index>(kPairRowAlign));
  }
  if (model) {
    ws->P2 = Eigen::MatrixXd::Zero(n, D);
    ws->Lb.resize(n);
    ws->La = Eigen::VectorXd::Zero(n);
  }
  PairBlockArgs k;
  k.dims = static_cast<size_t>(D);
  k.ldx = static_cast<size_t>(n_pad);
  k.y = ij_pad.data();
  k.ldy = static_cast<size_t>(n_pad);
  k.eb = ws->eb.data();
  k.bb = beta_b.data();
  k.ldp = static_cast<size_t>(n_pad);
  // A diagonal pair (a == b) has symmetric L and G: row block I is computed only up to the end of
  // its own columns (j < i0 + B) and kept (W: row blocks, block i0 at i0 * n); the blocks above
  // the diagonal are its blocks left of the diagonal, mirrored (G(J, I) = G(I, J)'), added to the
  // row sums and P1 of the earlier rows (gp2 model: and L beta) by pair_mirror afterwards. One
  // pair is one thread's: every sum in a fixed order.
  if (mirror) {  // grown, never shrunk: matchers of different n take turns on one thread
    if (ws->W.size() < n_pad * n) ws->W.resize(n_pad * n);
    if (model && ws->WL.size() < n_pad * n) ws->WL.resize(n_pad * n);
  }
  double sum = 0.0;
  for (Eigen::Index i0 = 0; i0 < n; i0 += kRowBlock) {
    const Eigen::Index B = std::min(kRowBlock, n - i0), B_pad = padded_rows(B);
    const Eigen::Index cols = mirror ? i0 + B : n;
    k.rows = static_cast<size_t>(B_pad);
    k.cols = static_cast<size_t>(cols);
    k.x = ws->iiQ2.data() + i0;
    k.ea = ws->ea.data() + i0;
    k.ba = ws->ba.data() + i0;
    k.t = ik_blocks ? ik_blocks + i0 * n : nullptr;
    k.ldt = static_cast<size_t>(B_pad);
    k.row_sum = ws->r.data() + i0;
    k.p = gradient ? ws->P1.data() + i0 : nullptr;
    k.col_sum = gradient && !mirror ? ws->c_partial.data() : nullptr;
    if (mirror) {
      k.g = ws->W.data() + i0 * n;
      k.l = model ? ws->WL.data() + i0 * n : nullptr;
      pair_block(k);
      if (model) {
        const Eigen::Map<const Eigen::MatrixXd> L(ws->WL.data() + i0 * n, B_pad, cols);
        ws->Lb.segment(i0, B).noalias() = L.topRows(B) * beta_b.head(cols);
      }
      continue;
    }
    ws->G.resize(B_pad, n);
    if (model) ws->L.resize(B_pad, n);
    k.g = ws->G.data();
    k.l = model ? ws->L.data() : nullptr;
    pair_block(k);
    sum += ws->r.segment(i0, B).sum();
    if (model) {
      const auto G = ws->G.topRows(B);
      const auto L = ws->L.topRows(B);
      ws->P2.noalias() += G.transpose() * ii.middleRows(i0, B);
      ws->Lb.segment(i0, B).noalias() = L * beta_b;
      ws->La.noalias() += L.transpose() * beta_a.segment(i0, B);
    }
  }
  if (gradient && !mirror) reduce_column_sums(ws->c_partial.data(), static_cast<size_t>(n), ws->c.data());
  if (mirror) {
    PairMirrorArgs m;
    m.rows = static_cast<size_t>(n_pad);
    m.cols = static_cast<size_t>(n);
    m.w = ws->W.data();
    m.row_sum = ws->r.data();
    if (gradient) {
      m.dims = static_cast<size_t>(D);
      m.y = ij_pad.data();
      m.ldy = static_cast<size_t>(n_pad);
      m.p = ws->P1.data();
      m.ldp = static_cast<size_t>(n_pad);
    }
    pair_mirror(m);
    if (model) {  // L beta_a of the earlier rows, from the mirrored blocks of L
      ws->bpad.resize(n_pad);
      ws->bpad.head(n) = beta_a;
      ws->bpad.tail(n_pad - n).setZero();
      m.dims = 1;
      m.w = ws->WL.data();
      m.y = ws->bpad.data();
      m.ldy = static_cast<size_t>(n_pad);
      m.row_sum = nullptr;
      m.p = ws->Lb.data();
      m.ldp = static_cast<size_t>(n);
      pair_mirror(m);
    }
    // Symmetric G: column sums = row sums, G' nu Lambda_a^-1 = G nu Lambda_b^-1, L' beta = L beta.
    for (Eigen::Index i0 = 0; i0 < n; i0 += kRowBlock) sum += ws->r.segment(i0, std::min(kRowBlock, n - i0)).sum();
    if (gradient) ws->c = ws->r;
    if (model) {
      ws->P2 = ws->P1.topRows(n);
      ws->La = ws->Lb;
    }
  }
  pr->sum = sum;
  if (!gradient) return;

  // Unit adjoint of t * sum: Gamma = t G is the adjoint of the exponent.
  const double t = pr->t;
  const auto& nu = tape.nu;
  const Eigen::VectorXd r = t * ws->r.head(n), cc = t * ws->c.head(n);
  // dQ = ii' diag(r) ii + ij' diag(c) ij + ii' P1 + P1' ii, t times, as the symmetric part of
  // M = ii' (diag(r) ii + 2 P1) + ij' diag(c) ij (padding rows: r, c, P1 and the copies are 0).
  Eigen::MatrixXd& Wm = ws->dq_rows;
  Wm.resize(n_pad, D);
  Eigen::MatrixXd M1(D, D), M2(D, D);
  PairScaledRowsArgs sr;
  sr.rows = static_cast<size_t>(n_pad);
  sr.dims = static_cast<size_t>(D);
  sr.ldz = sr.ldp = sr.ldo = static_cast<size_t>(n_pad);
  sr.out = Wm.data();
  PairColumnDotArgs cd;
  cd.rows = static_cast<size_t>(n_pad);
  cd.dims = static_cast<size_t>(D);
  cd.ldz = cd.ldw = static_cast<size_t>(n_pad);
  cd.w = Wm.data();
  sr.rho = ws->r.data();
  sr.z = cd.z = ii_pad.data();
  sr.p = ws->P1.data();
  pair_scaled_rows(sr);
  cd.out = M1.data();
  pair_column_dots(cd);
  sr.rho = ws->c.data();
  sr.z = cd.z = ij_pad.data();
  sr.p = nullptr;
  pair_scaled_rows(sr);
  cd.out = M2.data();
  pair_column_dots(cd);
  const Eigen::MatrixXd M = M1 + M2;
  const Eigen::MatrixXd dQ = (0.5 * t) * (M + M.transpose());
  const Eigen::VectorXd ila = tape.inv_lambda.col(a), ilb = tape.inv_lambda.col(b);
  const Eigen::VectorXd g = pr->Xi * (ii.transpose() * r + ij.transpose() * cc);  // 2 Q (...)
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
  const Eigen::MatrixXd P1 = t * ws->P1.topRows(n);
  const Eigen::MatrixXd dii = (r.asDiagonal() * ii + P1) * pr->Xi;  // 2 (...) Q
  const Eigen::MatrixXd dij = (cc.asDiagonal() * ij + t * ws->P2) * pr->Xi;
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
