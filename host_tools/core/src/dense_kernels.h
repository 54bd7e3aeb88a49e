// The trainer's dense O(n^2)-O(n^3) arithmetic on n x n kernel matrices (the SE kernel matrix, the
// Cholesky factor, the triangular inverse, L'L and the NLML gradient's sums), compiled twice: for the baseline x86-64
// the default build targets (SSE2) and for AVX2 + FMA. dense_kernels() picks one at run time with the pair kernel's
// choice (Highway's), so one binary runs everywhere and GP fitting, whose time is these operations, runs at AVX2 speed
// where the CPU has it. Eigen's own AVX-512 code was slower than its AVX2 code at the GP sizes (n = 150-1,000), so
// AVX-512 CPUs take the AVX2 build too, and every CPU with FMA gets the same bytes.
//
// Plain pointers, no Eigen types: the AVX2 build compiles Eigen in a namespace of its own
// (dense_kernels_avx2_fma.cc), and this interface is all the two builds share. Matrices are
// column-major and contiguous.
#ifndef SAFEPILCO_CORE_SRC_DENSE_KERNELS_H_
#define SAFEPILCO_CORE_SRC_DENSE_KERNELS_H_

#include <cstddef>

namespace safepilco::core::dense {

struct DenseKernels {
  const char* instruction_set;
  // k (rows_a x rows_b) = sf2 * exp(-max(|a_i|^2 + |b_j|^2 - 2 a_i.b_j, 0) / 2) for the rows of
  // a (rows_a x dims) and b (rows_b x dims).
  void (*se_kernel)(const double* a, std::ptrdiff_t rows_a, const double* b, std::ptrdiff_t rows_b, std::ptrdiff_t dims,
                    double sf2, double* k);
  // The lower triangle of the n x n matrix a replaced by its Cholesky factor L; false when a
  // pivot is not positive (NaN pivots pass: the caller checks the diagonal).
  bool (*cholesky_lower)(double* a, std::ptrdiff_t n);
  // Lower-triangular L -> L^-1 in place (the strictly upper part untouched).
  void (*invert_lower)(double* l, std::ptrdiff_t n);
  // The lower triangle of L'L for the lower triangle L of l, into w (its upper part untouched).
  void (*lower_gram)(const double* l, double* w, std::ptrdiff_t n);
  // The full GP's NLML gradient sums: G = (W - alpha alpha') .* K for the symmetric n x n W and K
  // (W's lower triangle in w, overwritten with G's; k whole), out (n x (dims + 1)) = G [xs 1] for
  // xs (n x dims).
  void (*nlml_gradient_sums)(double* w, const double* k, const double* alpha, const double* xs, std::ptrdiff_t n,
                             std::ptrdiff_t dims, double* out);
};

extern const DenseKernels kBaselineDenseKernels;
extern const DenseKernels kAvx2FmaDenseKernels;

// The build this CPU runs: AVX2 + FMA where Highway's dispatch would run AVX2 or better, else the
// baseline. Follows hwy::SetSupportedTargetsForTest, so tests can run both.
const DenseKernels& dense_kernels();

}  // namespace safepilco::core::dense

#endif  // SAFEPILCO_CORE_SRC_DENSE_KERNELS_H_
