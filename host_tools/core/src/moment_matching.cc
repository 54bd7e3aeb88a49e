// MATLAB gp0.m / gp2.m (moments) and the reverse pass that replaces gp0d.m / gp2d.m.
// Notation as algorithm.md 3.4: nu_i = x_i - m, A_a = (s + Lambda_a)^-1, q_ai = exp(-nu_i' A_a
// nu_i / 2), c_a = sf_a^2 / sqrt(det(Lambda_a^-1 s + I)); for a pair (a, b):
// R = s (Lambda_a^-1 + Lambda_b^-1) + I, Xi = R^-1 s and
// L_ij = exp(k_a(i) + k_b(j) + z_ij' Xi z_ij / 2), z_ij = Lambda_a^-1 nu_i + Lambda_b^-1 nu_j.
#include "safepilco/core/moment_matching.h"

#include <cmath>
#include <exception>
#include <stdexcept>
#include <vector>

#include "moment_matching_pair.h"
#include "pair_block_kernel.h"

namespace safepilco::core {

namespace {

constexpr double kMeanOnlyJitter = 1e-6;  // gp2: added to the diagonal of S

// Below this much work (n^2 D per pair, summed over pairs) threads cost more than they save.
bool worth_threads(Eigen::Index n, Eigen::Index D, Eigen::Index pairs) {
  return n * n * D * pairs >= (Eigen::Index{1} << 17);
}

Eigen::Index pair_index(Eigen::Index a, Eigen::Index b) { return a * (a + 1) / 2 + b; }

}  // namespace

const char* moment_matching_instruction_set() { return pair_block_target(); }

GpMomentMatcher::GpMomentMatcher(const GpPosterior& gp, GpMomentKind kind) : gp_(&gp), kind_(kind) {
  const Eigen::Index n = gp.size(), D = gp.input_dim(), E = gp.output_dim();
  if (gp.hyp.rows() != D + 2 || gp.beta.rows() != n || gp.beta.cols() != E) {
    throw std::invalid_argument("GpMomentMatcher: inconsistent GpPosterior (inputs/hyp/beta sizes)");
  }
  if (kind == GpMomentKind::kFull &&
      (static_cast<Eigen::Index>(gp.iK.size()) != E || (E > 0 && (gp.iK[0].rows() != n || gp.iK[0].cols() != n)))) {
    throw std::invalid_argument("GpMomentMatcher: gp0 needs one n x n iK per output");
  }
  if (gp.target_offset.size() != 0 && gp.target_offset.size() != E) {
    throw std::invalid_argument("GpMomentMatcher: target_offset must be empty or have E entries");
  }
  if (kind == GpMomentKind::kFull) {
    ik_blocks_.reserve(static_cast<size_t>(E));
    for (const Eigen::MatrixXd& iK : gp.iK) ik_blocks_.push_back(pack_row_blocks(iK));
  }
}

GpMoments GpMomentMatcher::forward(const Eigen::VectorXd& m, const Eigen::MatrixXd& s, GpMomentTape* tape) const {
  const GpPosterior& gp = *gp_;
  const Eigen::Index n = gp.size(), D = gp.input_dim(), E = gp.output_dim();
  if (m.size() != D || s.rows() != D || s.cols() != D) {
    throw std::invalid_argument("GpMomentMatcher::forward: input mean/covariance size != D");
  }
  GpMomentTape local;
  GpMomentTape& tp = tape ? *tape : local;
  tp.m = m;
  tp.s = s;
  tp.nu = gp.inputs.rowwise() - m.transpose();
  tp.inv_lambda = (-2.0 * gp.hyp.topRows(D)).array().exp().matrix();
  tp.A.resize(static_cast<size_t>(E));
  tp.c.resize(E);
  tp.q.resize(n, E);
  tp.M.resize(E);

  GpMoments out;
  out.V.resize(D, E);
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(D, D);
  for (Eigen::Index a = 0; a < E; ++a) {
    const Eigen::VectorXd il = (-gp.hyp.col(a).head(D)).array().exp().matrix();
    const Eigen::MatrixXd B = il.asDiagonal() * s * il.asDiagonal() + eye;
    const Eigen::LLT<Eigen::MatrixXd> llt(B);
    if (llt.info() != Eigen::Success) {
      throw std::runtime_error("gp moment matching: input covariance is not positive semi-definite");
    }
    const double sqrt_det_b = llt.matrixLLT().diagonal().prod();
    Eigen::MatrixXd& A = tp.A[static_cast<size_t>(a)];
    A = il.asDiagonal() * llt.solve(eye) * il.asDiagonal();
    const Eigen::MatrixXd nuA = tp.nu * A;
    tp.q.col(a) = (-0.5 * nuA.cwiseProduct(tp.nu).rowwise().sum()).array().exp().matrix();
    tp.c(a) = std::exp(2.0 * gp.hyp(D, a)) / sqrt_det_b;
    const Eigen::VectorXd lb = tp.q.col(a).cwiseProduct(gp.beta.col(a));
    tp.M(a) = tp.c(a) * lb.sum();
    out.V.col(a) = tp.c(a) * (A * (tp.nu.transpose() * lb));
  }

  tp.scaled_nu.resize(static_cast<size_t>(E));
  tp.log_k.resize(n, E);
  const Eigen::MatrixXd nu2 = tp.nu.cwiseAbs2();
  for (Eigen::Index a = 0; a < E; ++a) {
    Eigen::MatrixXd& scaled = tp.scaled_nu[static_cast<size_t>(a)];
    scaled.resize(padded_rows(n), D);
    scaled.topRows(n) = tp.nu * tp.inv_lambda.col(a).asDiagonal();
    scaled.bottomRows(scaled.rows() - n).setZero();
    tp.log_k.col(a) = (2.0 * gp.hyp(D, a)) - 0.5 * (nu2 * tp.inv_lambda.col(a)).array();
  }

  tp.pairs.resize(static_cast<size_t>(E * (E + 1) / 2));
  const bool full = kind_ == GpMomentKind::kFull;
  const bool gradient = tape != nullptr, model = gradient && !full;
  const Eigen::Index num_pairs = E * (E + 1) / 2;
  // An exception must not leave an OpenMP region (std::terminate): each pair's failure is kept
  // and the first in pair order is rethrown, so the error does not depend on the thread count.
  std::vector<std::exception_ptr> failures(static_cast<size_t>(num_pairs));
#pragma omp parallel if (worth_threads(n, D, num_pairs))
  {
    // Per thread and kept between calls (OpenMP reuses its threads): the diagonal pairs' W holds
    // n^2 doubles (730 KB at n = 300), not to be allocated and faulted in again on every call.
    static thread_local PairWorkspace ws;
#pragma omp for schedule(dynamic, 1)
    for (Eigen::Index q = 0; q < num_pairs; ++q) {
      // The E diagonal pairs first: with gp0's trace term they cost the most, and the dearest
      // work handed out first leaves the least idle time at the end.
      Eigen::Index a = q, b = q;
      if (q >= E) {
        const Eigen::Index o = q - E;  // the off-diagonal pairs a > b in order
        a = static_cast<Eigen::Index>((std::sqrt(8.0 * static_cast<double>(o) + 1.0) + 1.0) / 2.0);
        b = o - (a - 1) * a / 2;
      }
      const Eigen::Index p = pair_index(a, b);
      GpMomentTape::Pair& pr = tp.pairs[static_cast<size_t>(p)];
      try {
        setup_pair(tp, a, b, &pr);
        const double* ik_blocks = full && a == b ? ik_blocks_[static_cast<size_t>(a)].data() : nullptr;
        pair_forward(gp, tp, a, b, ik_blocks, gradient, model, /*symmetric=*/true, &ws, &pr);
      } catch (...) {
        failures[static_cast<size_t>(p)] = std::current_exception();
      }
    }
  }
  for (const std::exception_ptr& failure : failures) {
    if (failure) std::rethrow_exception(failure);
  }

  out.S.resize(E, E);
  for (Eigen::Index a = 0; a < E; ++a) {
    for (Eigen::Index b = 0; b <= a; ++b) {
      const GpMomentTape::Pair& pr = tp.pairs[static_cast<size_t>(pair_index(a, b))];
      double v = pr.t * pr.sum - tp.M(a) * tp.M(b);
      if (a == b) v += full ? std::exp(2.0 * gp.hyp(D, a)) : kMeanOnlyJitter;
      out.S(a, b) = v;
      out.S(b, a) = v;
    }
  }
  out.M = tp.M;
  if (gp.target_offset.size() == E) out.M += gp.target_offset;
  return out;
}

void GpMomentMatcher::backward(const GpMomentTape& tp, const Eigen::VectorXd& dM, const Eigen::MatrixXd& dS,
                               const Eigen::MatrixXd& dV, Eigen::Ref<Eigen::VectorXd> dm,
                               Eigen::Ref<Eigen::MatrixXd> ds, GpModelAdjoint* model) const {
  const GpPosterior& gp = *gp_;
  const Eigen::Index n = gp.size(), D = gp.input_dim(), E = gp.output_dim();
  const bool full = kind_ == GpMomentKind::kFull;
  const bool want_model = model != nullptr;

  // Symmetric weights of the pair outputs: S(a, b) and S(b, a) are the same quantity.
  Eigen::MatrixXd omega = Eigen::MatrixXd::Zero(E, E);
  if (dS.size() != 0) {
    for (Eigen::Index a = 0; a < E; ++a) {
      for (Eigen::Index b = 0; b <= a; ++b) omega(a, b) = a == b ? dS(a, a) : dS(a, b) + dS(b, a);
    }
  }
  Eigen::VectorXd dMraw = dM.size() != 0 ? dM : Eigen::VectorXd::Zero(E);
  for (Eigen::Index a = 0; a < E; ++a) {
    for (Eigen::Index b = 0; b <= a; ++b) {
      dMraw(a) -= omega(a, b) * tp.M(b);
      dMraw(b) -= omega(a, b) * tp.M(a);
    }
  }

  if (want_model && full) {
    throw std::invalid_argument("GpMomentMatcher::backward: model adjoints are for gp2 (kMeanOnly) only");
  }

  // Fixed-order reduction of the pairs' unit gradients: the same bytes whatever the threads.
  Eigen::VectorXd dnu_sum = Eigen::VectorXd::Zero(D);
  Eigen::MatrixXd ds_acc = Eigen::MatrixXd::Zero(D, D);
  Eigen::MatrixXd dinv_lambda;
  if (want_model) {
    model->inputs = Eigen::MatrixXd::Zero(n, D);
    model->beta = Eigen::MatrixXd::Zero(n, E);
    model->hyp = Eigen::MatrixXd::Zero(D + 2, E);
    dinv_lambda = Eigen::MatrixXd::Zero(D, E);
  }
  for (Eigen::Index a = 0; a < E; ++a) {
    for (Eigen::Index b = 0; b <= a; ++b) {
      const double w = omega(a, b);
      if (w == 0.0) continue;
      const GpMomentTape::PairGradient& u = tp.pairs[static_cast<size_t>(pair_index(a, b))].unit;
      dnu_sum += w * u.dnu_sum;
      ds_acc += w * u.ds;
      if (want_model) {
        model->inputs += w * u.dnu;
        model->beta.col(a) += w * u.dbeta_a;
        model->beta.col(b) += w * u.dbeta_b;
        dinv_lambda.col(a) += w * u.dinv_lambda_a;
        dinv_lambda.col(b) += w * u.dinv_lambda_b;
        model->hyp(D, a) += w * u.dlogsf_a;
        model->hyp(D, b) += w * u.dlogsf_b;
      }
    }
  }

  // Mean and V = c A nu' (q .* beta).
  for (Eigen::Index a = 0; a < E; ++a) {
    const Eigen::MatrixXd& A = tp.A[static_cast<size_t>(a)];
    const double c = tp.c(a);
    const Eigen::VectorXd dVa = dV.size() != 0 ? Eigen::VectorXd(dV.col(a)) : Eigen::VectorXd::Zero(D);
    const double dMa = dMraw(a);
    if (dMa == 0.0 && dVa.isZero(0.0)) continue;
    const Eigen::VectorXd lb = tp.q.col(a).cwiseProduct(gp.beta.col(a));
    const Eigen::VectorXd u = tp.nu.transpose() * lb;
    const double w = lb.sum();
    const Eigen::VectorXd Au = A * u;
    const double dc = dMa * w + dVa.dot(Au);
    const Eigen::VectorXd du = c * (A * dVa);
    Eigen::MatrixXd dA = c * dVa * u.transpose();
    const Eigen::VectorXd dlb = (tp.nu * du).array() + dMa * c;
    const Eigen::VectorXd qq = dlb.cwiseProduct(gp.beta.col(a)).cwiseProduct(tp.q.col(a));
    dA.noalias() -= 0.5 * tp.nu.transpose() * qq.asDiagonal() * tp.nu;
    dnu_sum += w * du - A * (tp.nu.transpose() * qq);
    const Eigen::MatrixXd AdAA = A * dA * A;
    ds_acc += -0.5 * dc * c * A - AdAA;
    if (want_model) {
      model->inputs.noalias() += lb * du.transpose();
      model->inputs.noalias() -= qq.asDiagonal() * (tp.nu * A);
      model->beta.col(a) += dlb.cwiseProduct(tp.q.col(a));
      model->hyp(D, a) += 2.0 * c * dc;
      for (Eigen::Index d = 0; d < D; ++d) {
        const double lam = 1.0 / tp.inv_lambda(d, a);
        model->hyp(d, a) += dc * c * (1.0 - A(d, d) * lam) - 2.0 * lam * AdAA(d, d);
      }
    }
  }

  dm -= dnu_sum;
  ds += 0.5 * (ds_acc + ds_acc.transpose());
  if (want_model) {
    model->hyp.topRows(D) -= 2.0 * tp.inv_lambda.cwiseProduct(dinv_lambda);
  }
}

}  // namespace safepilco::core
