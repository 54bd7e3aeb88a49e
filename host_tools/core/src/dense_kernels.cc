// The dense kernels' one definition, compiled as it stands for the baseline (kBaselineDenseKernels)
// and again, with AVX2 + FMA and Eigen renamed, by dense_kernels_avx2_fma.cc.
#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "dense_kernels.h"

namespace safepilco::core::dense {
namespace {

using Matrix = Eigen::MatrixXd;
using MatrixMap = Eigen::Map<Matrix>;
using ConstMatrixMap = Eigen::Map<const Matrix>;

constexpr Eigen::Index kLeafSize = 64;

void se_kernel(const double* a, std::ptrdiff_t rows_a, const double* b, std::ptrdiff_t rows_b, std::ptrdiff_t dims,
               double sf2, double* k) {
  const ConstMatrixMap A(a, rows_a, dims), B(b, rows_b, dims);
  MatrixMap K(k, rows_a, rows_b);
  K.noalias() = -2.0 * A * B.transpose();
  K.colwise() += A.rowwise().squaredNorm();
  K.rowwise() += B.rowwise().squaredNorm().transpose();
  K.array() = sf2 * (-0.5 * K.array().max(0.0)).exp();
}

bool cholesky_lower(double* a, std::ptrdiff_t n) {
  MatrixMap A(a, n, n);
  const Eigen::LLT<Eigen::Ref<Matrix>> llt(A);
  return llt.info() == Eigen::Success;
}

// With L = [A 0; B C], L^-1 = [A^-1 0; -C^-1 B A^-1  C^-1]; the off-diagonal block is formed by
// in-place triangular solves with the original A and C before those are inverted.
void invert_lower_block(Eigen::Ref<Matrix> L) {
  const Eigen::Index n = L.rows();
  if (n <= kLeafSize) {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kLeafSize, kLeafSize> inv = Matrix::Identity(n, n);
    L.triangularView<Eigen::Lower>().solveInPlace(inv);
    L.triangularView<Eigen::Lower>() = inv;
    return;
  }
  const Eigen::Index k = n / 2;
  auto A = L.topLeftCorner(k, k);
  auto B = L.bottomLeftCorner(n - k, k);
  auto C = L.bottomRightCorner(n - k, n - k);
  C.triangularView<Eigen::Lower>().solveInPlace(B);
  A.triangularView<Eigen::Lower>().template solveInPlace<Eigen::OnTheRight>(B);
  B = -B;
  invert_lower_block(A);
  invert_lower_block(C);
}

void invert_lower(double* l, std::ptrdiff_t n) { invert_lower_block(MatrixMap(l, n, n)); }

// With L = [A 0; B C]: L'L = [A'A + B'B, B'C; C'B, C'C].
void lower_gram_block(const Eigen::Ref<const Matrix>& L, Eigen::Ref<Matrix> W) {
  const Eigen::Index n = L.rows();
  if (n <= kLeafSize) {
    W.triangularView<Eigen::Lower>() =
        L.triangularView<Eigen::Lower>().transpose() * L.triangularView<Eigen::Lower>().toDenseMatrix();
    return;
  }
  const Eigen::Index k = n / 2;
  const auto B = L.bottomLeftCorner(n - k, k);
  const auto C = L.bottomRightCorner(n - k, n - k);
  lower_gram_block(L.topLeftCorner(k, k), W.topLeftCorner(k, k));
  W.topLeftCorner(k, k).selfadjointView<Eigen::Lower>().rankUpdate(B.transpose());
  W.bottomLeftCorner(n - k, k).noalias() = C.triangularView<Eigen::Lower>().transpose() * B;
  lower_gram_block(C, W.bottomRightCorner(n - k, n - k));
}

void lower_gram(const double* l, double* w, std::ptrdiff_t n) {
  lower_gram_block(ConstMatrixMap(l, n, n), MatrixMap(w, n, n));
}

void nlml_gradient_sums(double* w, const double* k, const double* alpha, const double* xs, std::ptrdiff_t n,
                        std::ptrdiff_t dims, double* out) {
  MatrixMap W(w, n, n);
  const ConstMatrixMap K(k, n, n), Xs(xs, n, dims);
  const Eigen::Map<const Eigen::VectorXd> a(alpha, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::Index below = n - j;
    W.col(j).tail(below) = (W.col(j).tail(below) - a(j) * a.tail(below)).cwiseProduct(K.col(j).tail(below));
  }
  Matrix rhs(n, dims + 1);
  rhs.leftCols(dims) = Xs;
  rhs.col(dims).setOnes();
  MatrixMap(out, n, dims + 1).noalias() = W.selfadjointView<Eigen::Lower>() * rhs;
}

}  // namespace

#ifdef SAFEPILCO_DENSE_KERNELS_AVX2_FMA
extern const DenseKernels kAvx2FmaDenseKernels = {"AVX2+FMA",   se_kernel,  cholesky_lower,
                                                  invert_lower, lower_gram, nlml_gradient_sums};
#else
extern const DenseKernels kBaselineDenseKernels = {"baseline",   se_kernel,  cholesky_lower,
                                                   invert_lower, lower_gram, nlml_gradient_sums};
#endif

}  // namespace safepilco::core::dense
