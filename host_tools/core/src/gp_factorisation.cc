#include "safepilco/core/gp_factorisation.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "dense_kernels.h"

namespace safepilco::core {

// The dense kernels' bytes do not depend on where a matrix lies only if its blocks are aligned to
// the AVX2 build's packets (CMakeLists.txt sets this for every host translation unit).
static_assert(EIGEN_DEFAULT_ALIGN_BYTES >= 32, "host Eigen heap blocks must be 32-byte aligned for the dense kernels");

void scale_inputs(const Eigen::MatrixXd& X, const Eigen::VectorXd& log_lengthscales, Eigen::MatrixXd& Xs) {
  Xs.resize(X.rows(), X.cols());
  Xs.noalias() = X * (-log_lengthscales.array()).exp().matrix().asDiagonal();
}

Eigen::MatrixXd scale_inputs(const Eigen::MatrixXd& X, const Eigen::VectorXd& log_lengthscales) {
  Eigen::MatrixXd Xs;
  scale_inputs(X, log_lengthscales, Xs);
  return Xs;
}

void se_kernel(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double sf2, Eigen::MatrixXd& K) {
  if (A.cols() != B.cols()) throw std::invalid_argument("se_kernel: A and B have different numbers of columns");
  K.resize(A.rows(), B.rows());
  dense::dense_kernels().se_kernel(A.data(), A.rows(), B.data(), B.rows(), A.cols(), sf2, K.data());
}

Eigen::MatrixXd se_kernel(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double sf2) {
  Eigen::MatrixXd K;
  se_kernel(A, B, sf2, K);
  return K;
}

Eigen::MatrixXd se_kernel(const Eigen::MatrixXd& x, const Eigen::VectorXd& hyp_column) {
  const Eigen::Index D = x.cols();
  const Eigen::MatrixXd xs = scale_inputs(x, hyp_column.head(D));
  return se_kernel(xs, xs, std::exp(2.0 * hyp_column(D)));
}

bool shifted_cholesky(const Eigen::MatrixXd& K, double shift, Eigen::MatrixXd& factor) {
  if (K.rows() != K.cols() || !K.allFinite() || !std::isfinite(shift)) return false;
  factor = K;
  factor.diagonal().array() += shift;
  if (!dense::dense_kernels().cholesky_lower(factor.data(), factor.rows())) return false;
  // Eigen accepts NaN pivots; require a positive finite diagonal.
  const auto d = factor.diagonal().array();
  return d.isFinite().all() && (d > 0.0).all();
}

const char* dense_instruction_set() { return dense::dense_kernels().instruction_set; }

double log_det_from_factor(const Eigen::MatrixXd& factor) { return 2.0 * factor.diagonal().array().log().sum(); }

Eigen::VectorXd solve_with_factor(const Eigen::MatrixXd& factor, const Eigen::VectorXd& y) {
  Eigen::VectorXd x = factor.triangularView<Eigen::Lower>().solve(y);
  factor.triangularView<Eigen::Lower>().transpose().solveInPlace(x);
  return x;
}

namespace {
// The lower triangle of (L L')^-1 into inv (its upper part unset); factor's lower triangle
// becomes L^-1.
void lower_inverse_from_factor(Eigen::MatrixXd& factor, Eigen::MatrixXd& inv) {
  const Eigen::Index n = factor.rows();
  dense::dense_kernels().invert_lower(factor.data(), n);
  inv.resize(n, n);
  dense::dense_kernels().lower_gram(factor.data(), inv.data(), n);
}
}  // namespace

void inverse_from_factor(Eigen::MatrixXd& factor, Eigen::MatrixXd& inv) {
  lower_inverse_from_factor(factor, inv);
  factor.triangularView<Eigen::StrictlyUpper>().setZero();
  inv.triangularView<Eigen::StrictlyUpper>() = inv.transpose();
}

double nlml_gradient_sums(Eigen::MatrixXd& factor, const Eigen::MatrixXd& K, const Eigen::VectorXd& alpha,
                          const Eigen::MatrixXd& xs, Eigen::MatrixXd& w, Eigen::MatrixXd& sums) {
  lower_inverse_from_factor(factor, w);
  const double trace_w = w.trace() - alpha.squaredNorm();
  const Eigen::Index n = factor.rows();
  sums.resize(n, xs.cols() + 1);
  dense::dense_kernels().nlml_gradient_sums(w.data(), K.data(), alpha.data(), xs.data(), n, xs.cols(), sums.data());
  return trace_w;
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
  Eigen::MatrixXd L;
  for (Eigen::Index a = 0; a < E; ++a) {
    const Eigen::MatrixXd K = se_kernel(inputs, hyp.col(a));
    if (!shifted_cholesky(K, std::exp(2.0 * hyp(D + 1, a)), L)) {
      throw std::runtime_error("full_gp_posterior: K + sn^2 I is not positive definite for output " +
                               std::to_string(a));
    }
    gp.beta.col(a) = solve_with_factor(L, targets.col(a));
    inverse_from_factor(L, gp.iK[static_cast<size_t>(a)]);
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
