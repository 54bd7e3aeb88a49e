// The inner loop of gp0/gp2 moment matching (algorithm.md 3.4): one row block of the n x n pair
// matrices L and G, with the sums the gradient needs, in one pass over vector registers. Compiled
// for several instruction sets (Highway: AVX-512, AVX2 + FMA, SSE4, and a portable fallback) and
// chosen at run time, so one binary is fast on every x86-64. Internal to moment_matching_pair.cc.
//
// Every lane holds one row i and sums over j in order, so a row's result does not depend on the
// vector width: the targets with FMA (AVX2, AVX-512) give the same bytes; SSE4 and the fallback
// (no FMA) round differently, within the parity tolerances.
#ifndef SAFEPILCO_CORE_SRC_PAIR_BLOCK_KERNEL_H_
#define SAFEPILCO_CORE_SRC_PAIR_BLOCK_KERNEL_H_

#include <cstddef>

namespace safepilco::core {

// Rows of a block are padded to a multiple of this (the widest vector, AVX-512: 8 doubles).
// Padding rows must have exponent -infinity (ea) and weight 0 (ba, T) so they add nothing.
constexpr std::size_t kPairRowAlign = 8;

// The fixed order every kPairRowAlign partial sums are added in (row i in partial sum i mod 8).
inline double sum_of_partials(const double* l) {
  static_assert(kPairRowAlign == 8, "eight partial sums");
  return ((l[0] + l[1]) + (l[2] + l[3])) + ((l[4] + l[5]) + (l[6] + l[7]));
}

// For i < rows (a multiple of kPairRowAlign), j < cols:
//   L(i, j) = exp(ea[i] + eb[j] + sum_k X(i, k) Y(j, k))
//   G(i, j) = L(i, j) (ba[i] bb[j] - T(i, j))      (T = 0 when t is null)
// Column-major, element (i, j) of M at m[i + j * ldm]. Writes G (ld = rows), L when l is not
// null (ld = rows), row_sum[i] = sum_j G(i, j), and when p is not null P(i, k) = sum_j G(i, j)
// Y(j, k) (ld = ldp). When col_sum is not null, adds G(i, j) to col_sum[j * kPairRowAlign +
// i mod kPairRowAlign]: partial column sums that add up over calls for successive row blocks, the
// same bytes whatever the vector width (reduce_column_sums finishes them). std::exp semantics at
// the edges: NaN stays NaN, exponents above 706 give +infinity, below -708 give 0 (std::exp: at
// most 3e-308); within, at most 1 ulp from the exact value (Highway's polynomial).
struct PairBlockArgs {
  std::size_t rows = 0, cols = 0, dims = 0;
  const double* x = nullptr;  // rows x dims, ld = ldx
  std::size_t ldx = 0;
  const double* y = nullptr;  // cols x dims, ld = ldy
  std::size_t ldy = 0;
  const double* ea = nullptr;  // rows
  const double* eb = nullptr;  // cols
  const double* ba = nullptr;  // rows
  const double* bb = nullptr;  // cols
  const double* t = nullptr;   // rows x cols, ld = ldt, or null
  std::size_t ldt = 0;
  double* g = nullptr;        // rows x cols
  double* l = nullptr;        // rows x cols, or null
  double* row_sum = nullptr;  // rows
  double* p = nullptr;        // rows x dims, ld = ldp, or null
  std::size_t ldp = 0;
  double* col_sum = nullptr;  // cols x kPairRowAlign partial sums, added to, or null
};

void pair_block(const PairBlockArgs& args);

// sum[j] = the kPairRowAlign partial sums of column j (pair_block's col_sum), added in a fixed order.
void reduce_column_sums(const double* col_sum, std::size_t cols, double* sum);

// The mirrored half of a symmetric pair matrix W whose row blocks of kPairRowAlign rows were
// computed only up to their own diagonal block. W is stored in those row blocks: the block of
// rows i0 .. i0 + kPairRowAlign at w + i0 * cols, column-major with ld kPairRowAlign (pair_block's
// G for rows = kPairRowAlign). For each column j < cols, over the rows i of the blocks below j's
// (i from (j / kPairRowAlign + 1) kPairRowAlign to rows, a multiple of kPairRowAlign), adds to
// row_sum[j] (when not null) sum_i W(i, j) and to P(j, k) sum_i W(i, j) Y(i, k), k < dims (when
// p is not null). Each sum runs over kPairRowAlign partial sums (row i in partial sum i mod
// kPairRowAlign) reduced in a fixed order, so the targets with FMA (AVX2, AVX-512) agree.
struct PairMirrorArgs {
  std::size_t rows = 0, cols = 0, dims = 0;
  const double* w = nullptr;  // rows x cols in row blocks
  const double* y = nullptr;  // rows x dims, ld = ldy
  std::size_t ldy = 0;
  double* row_sum = nullptr;  // cols, or null
  double* p = nullptr;        // cols x dims, ld = ldp, or null
  std::size_t ldp = 0;
};

void pair_mirror(const PairMirrorArgs& args);

// The pair's rank-D set-up: for i < rows (a multiple of kPairRowAlign), AM(i, l) = sum_k A(i, k)
// M(k, l) (M dims x dims, column-major, ld = dims; written when am is not null, ld = ldam) and
// quad[i] = sum_l AM(i, l) A(i, l). Every row's sums run over k and l in order: the same bytes on
// every instruction set with FMA.
struct PairRowProductArgs {
  std::size_t rows = 0, dims = 0;
  const double* a = nullptr;  // rows x dims, ld = lda
  std::size_t lda = 0;
  const double* m = nullptr;  // dims x dims
  double* am = nullptr;       // rows x dims, ld = ldam, or null
  std::size_t ldam = 0;
  double* quad = nullptr;  // rows
};

void pair_row_products(const PairRowProductArgs& args);

// The pair's D x D reductions: out(k, l) = sum_{i < rows} Z(i, k) W(i, l) for k, l < dims (rows a
// multiple of kPairRowAlign; out column-major, ld = dims), each over kPairRowAlign partial sums
// (row i in partial sum i mod kPairRowAlign) added by sum_of_partials: the same bytes on every
// instruction set with FMA.
struct PairColumnDotArgs {
  std::size_t rows = 0, dims = 0;
  const double* z = nullptr;  // rows x dims, ld = ldz
  std::size_t ldz = 0;
  const double* w = nullptr;  // rows x dims, ld = ldw
  std::size_t ldw = 0;
  double* out = nullptr;  // dims x dims
};

void pair_column_dots(const PairColumnDotArgs& args);

// The gradient's right-hand factors for pair_column_dots: out(i, l) = rho_i Z(i, l) + 2 P(i, l)
// in one rounding (rho_i Z(i, l) alone when p is null) for i < rows (a multiple of
// kPairRowAlign), l < dims, column-major. The same bytes on every instruction set with FMA.
struct PairScaledRowsArgs {
  std::size_t rows = 0, dims = 0;
  const double* rho = nullptr;  // rows
  const double* z = nullptr;    // rows x dims, ld = ldz
  std::size_t ldz = 0;
  const double* p = nullptr;  // rows x dims, ld = ldp, or null
  std::size_t ldp = 0;
  double* out = nullptr;  // rows x dims, ld = ldo
  std::size_t ldo = 0;
};

void pair_scaled_rows(const PairScaledRowsArgs& args);

// The instruction set the kernel runs with on this machine (e.g. "AVX3" = AVX-512, "AVX2"), for
// run records: results can differ in the last bits between machines with and without FMA.
const char* pair_block_target();

}  // namespace safepilco::core

#endif  // SAFEPILCO_CORE_SRC_PAIR_BLOCK_KERNEL_H_
