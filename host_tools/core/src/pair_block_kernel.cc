// Highway compiles this file once per instruction set (foreach_target.h re-includes it) and
// HWY_DYNAMIC_DISPATCH picks the best one the CPU supports at the first call.
#include "pair_block_kernel.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/pair_block_kernel.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace safepilco::core {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;

// exp with std::exp's behaviour at the edges. Highway's polynomial (hn::Exp's, at most 1 ulp) on
// r = x - k ln 2, |r| <= ln 2 / 2, but k from the round-to-nearest shifter and 2^k put straight
// into the exponent bits: about 10 instructions fewer per vector than hn::Exp, whose int32
// conversions and two-step scaling serve results below 2^-1022. Those (x < -708, at most 3e-308)
// are 0 here, NaN stays NaN (hn::Exp maps it to 0: a NaN model must reach the optimiser's failure
// containment) and x > 706 is +infinity, on a path taken only by a vector with such a lane.
HWY_INLINE V ExpLikeStd(D d, V x) {
  const hn::RebindToSigned<D> di;
  const V shifter = hn::Set(d, 6755399441055744.0);  // 1.5 * 2^52: t's low bits hold round(x / ln 2)
  const V t = hn::MulAdd(x, hn::Set(d, 1.4426950408889634074), shifter);
  const V k = hn::Sub(t, shifter);
  V r = hn::NegMulAdd(k, hn::Set(d, 6.93147180369123816490e-01), x);  // ln 2 in two parts (fdlibm's)
  r = hn::NegMulAdd(k, hn::Set(d, 1.90821492927058770002e-10), r);
  const V p = hn::Add(hn::impl::ExpImpl<double>().ExpPoly(d, r), hn::Set(d, 1.0));  // exp(r)
  const V y = hn::BitCast(d, hn::Add(hn::BitCast(di, p), hn::ShiftLeft<52>(hn::BitCast(di, t))));
  // Underflow without a branch: far-apart points make it common, and mixed vectors would
  // mispredict. NaN (no lane of it is <= 706) and overflow are the rare branch.
  const V kept = hn::IfThenElseZero(hn::Ge(x, hn::Set(d, -708.0)), y);
  const V highest = hn::Set(d, 706.0);
  if (HWY_LIKELY(hn::AllTrue(d, hn::Le(x, highest)))) return kept;
  return hn::IfThenElse(hn::IsNaN(x), x, hn::IfThenElse(hn::Gt(x, highest), hn::Set(d, HUGE_VAL), kept));
}

// The exponent's and P's passes take up to this many k at once, their K vectors of X (or
// accumulators) in registers: 16 with 32 vector registers (AVX-512), else 8. D <= 16 is one pass
// of D independent sums there (a pass of 2 accumulators would wait on its FMAs' latency). Grouping
// k does not change any sum's order.
constexpr size_t kLargestGroup = hn::MaxLanes(D()) >= 8 ? 16 : 8;

// f(std::integral_constant<int, K>()) for group = K, K <= kMax.
template <int K, int kMax, class F>
HWY_INLINE void WithGroup(size_t group, const F& f) {
  if constexpr (K < kMax) {
    if (group != static_cast<size_t>(K)) return WithGroup<K + 1, kMax>(group, f);
  }
  f(std::integral_constant<int, K>());
}

// For each column j: start(j) + sum over the K columns k0 .. k0 + K of X (the chunk's rows at x)
// times Y(j, k), k in order, stored at g + j ldg.
template <int K, class Start>
HWY_INLINE void AddProducts(D d, const double* HWY_RESTRICT x, size_t ldx, const double* HWY_RESTRICT y, size_t ldy,
                            size_t cols, const Start& start, double* HWY_RESTRICT g, size_t ldg) {
  V xk[K];
  for (int k = 0; k < K; ++k) xk[k] = hn::LoadU(d, x + static_cast<size_t>(k) * ldx);
  for (size_t j = 0; j < cols; ++j) {
    V v = start(j);
    for (int k = 0; k < K; ++k) v = hn::MulAdd(xk[k], hn::Set(d, y[j + static_cast<size_t>(k) * ldy]), v);
    hn::StoreU(v, d, g + j * ldg);
  }
}

// P(chunk, k0 .. k0 + K) = sum_j G(chunk, j) Y(j, k).
template <int K>
HWY_INLINE void StoreProducts(D d, const double* HWY_RESTRICT g, size_t ldg, const double* HWY_RESTRICT y, size_t ldy,
                              size_t cols, double* HWY_RESTRICT p, size_t ldp) {
  V pk[K];
  for (int k = 0; k < K; ++k) pk[k] = hn::Zero(d);
  for (size_t j = 0; j < cols; ++j) {
    const V gj = hn::LoadU(d, g + j * ldg);
    for (int k = 0; k < K; ++k) pk[k] = hn::MulAdd(gj, hn::Set(d, y[j + static_cast<size_t>(k) * ldy]), pk[k]);
  }
  for (int k = 0; k < K; ++k) hn::StoreU(pk[k], d, p + static_cast<size_t>(k) * ldp);
}

// Chunk by chunk (rows r0 .. r0 + N): the exponent, its k in groups (one load and store of the
// chunk's partial exponents per group), the first group starting from ea + eb; then exp and G in
// a pass of their own (exp's registers and long dependency chain beside a group's spilled); then
// P. The chunk's values stay in L1 between passes.
void PairBlockKernel(const PairBlockArgs& args) {
  const PairBlockArgs a = args;  // locals: the stores below cannot alias them
  const D d;
  const size_t N = hn::Lanes(d);
  const size_t ld = a.rows;
  for (size_t r0 = 0; r0 < a.rows; r0 += N) {
    double* HWY_RESTRICT g = a.g + r0;  // column j of the chunk at g + j * ld
    const V ea = hn::LoadU(d, a.ea + r0);
    const V ba = hn::LoadU(d, a.ba + r0);
    // Even and odd columns summed apart: half the rounding error of one running sum (gp0's trace
    // term cancels large terms) and half the dependency chain.
    V row_sum_even = hn::Zero(d), row_sum_odd = hn::Zero(d);
    const auto from_e = [&](size_t j) { return hn::Add(ea, hn::Set(d, a.eb[j])); };
    const auto from_g = [&](size_t j) { return hn::LoadU(d, g + j * ld); };
    for (size_t k = 0; k < a.dims;) {
      const size_t group = std::min(a.dims - k, kLargestGroup);
      const double* x = a.x + r0 + k * a.ldx;
      const double* y = a.y + k * a.ldy;
      const auto pass = [&](const auto& start) {
        WithGroup<1, kLargestGroup>(
            group, [&](auto size) { AddProducts<decltype(size)::value>(d, x, a.ldx, y, a.ldy, a.cols, start, g, ld); });
      };
      k == 0 ? pass(from_e) : pass(from_g);
      k += group;
    }
    for (size_t j = 0; j < a.cols; ++j) {
      const V l = ExpLikeStd(d, from_g(j));
      if (a.l) hn::StoreU(l, d, a.l + r0 + j * ld);
      V w = hn::Mul(ba, hn::Set(d, a.bb[j]));
      if (a.t) w = hn::Sub(w, hn::LoadU(d, a.t + r0 + j * a.ldt));
      const V gj = hn::Mul(l, w);
      hn::StoreU(gj, d, g + j * ld);
      if (a.col_sum) {
        double* c = a.col_sum + j * kPairRowAlign + r0 % kPairRowAlign;
        hn::StoreU(hn::Add(hn::LoadU(d, c), gj), d, c);
      }
      if (j % 2 == 0) {
        row_sum_even = hn::Add(row_sum_even, gj);
      } else {
        row_sum_odd = hn::Add(row_sum_odd, gj);
      }
    }
    hn::StoreU(hn::Add(row_sum_even, row_sum_odd), d, a.row_sum + r0);

    if (!a.p) continue;
    for (size_t k = 0; k < a.dims;) {
      const size_t group = std::min(a.dims - k, kLargestGroup);
      WithGroup<1, kLargestGroup>(group, [&](auto size) {
        StoreProducts<decltype(size)::value>(d, g, ld, a.y + k * a.ldy, a.ldy, a.cols, a.p + r0 + k * a.ldp, a.ldp);
      });
      k += group;
    }
  }
}

// The mirror's sums: kPairRowAlign partial sums per output (row i in partial sum i mod
// kPairRowAlign, in kMirrorVectors vectors), whatever the vector width, reduced in a fixed order.
using DM = hn::CappedTag<double, kPairRowAlign>;
using VM = hn::Vec<DM>;
constexpr size_t kMirrorLanes = hn::MaxLanes(DM());
constexpr size_t kMirrorVectors = kPairRowAlign / kMirrorLanes;
static_assert(kMirrorLanes * kMirrorVectors == kPairRowAlign, "whole vectors per row block");
static_assert(kPairRowAlign == 8, "the fixed reduction below sums 8 partial sums");

HWY_INLINE double ReducePartialSums(DM d, const VM* acc) {
  alignas(64) double l[kPairRowAlign];
  for (size_t m = 0; m < kMirrorVectors; ++m) hn::Store(acc[m], d, l + m * kMirrorLanes);
  return sum_of_partials(l);
}

// The mirror's and the column dots' passes take up to this many products at once, each with
// kMirrorVectors accumulators in registers: 16 with 32 vector registers (one vector per row block,
// AVX-512), else 4. Grouping them does not change any sum's order.
constexpr size_t kDotGroup = kMirrorVectors == 1 ? 16 : 4;

// out[k ldo] += sum_i W(i, j) Y(i, k) for k < K, and with kSum *sum += sum_i W(i, j), over the
// row blocks from row begin to rows; w: W(begin, j), the next block's at w + block_stride.
template <int K, bool kSum>
HWY_INLINE void MirrorDots(DM d, const double* HWY_RESTRICT w, size_t block_stride, size_t begin, size_t rows,
                           const double* HWY_RESTRICT y, size_t ldy, double* out, size_t ldo, double* sum) {
  static_assert(K >= 0 && K <= static_cast<int>(kDotGroup) && (K > 0 || kSum), "a pass's accumulators in registers");
  VM acc[K + 1][kMirrorVectors];  // acc[K]: the plain sum
  for (int k = 0; k <= K; ++k) {
    for (size_t m = 0; m < kMirrorVectors; ++m) acc[k][m] = hn::Zero(d);
  }
  for (size_t i = begin; i < rows; i += kPairRowAlign, w += block_stride) {
    for (size_t m = 0; m < kMirrorVectors; ++m) {
      const VM wv = hn::LoadU(d, w + m * kMirrorLanes);
      if constexpr (kSum) acc[K][m] = hn::Add(acc[K][m], wv);
      const size_t r = i + m * kMirrorLanes;
      for (int k = 0; k < K; ++k) {
        acc[k][m] = hn::MulAdd(wv, hn::LoadU(d, y + r + static_cast<size_t>(k) * ldy), acc[k][m]);
      }
    }
  }
  for (int k = 0; k < K; ++k) out[static_cast<size_t>(k) * ldo] += ReducePartialSums(d, acc[k]);
  if constexpr (kSum) *sum += ReducePartialSums(d, acc[K]);
}

// P's k in groups of up to kDotGroup; the row sum rides on the first pass.
template <bool kSum>
HWY_INLINE void MirrorColumn(DM d, const PairMirrorArgs& a, const double* w, size_t block_stride, size_t begin,
                             size_t j) {
  double* sum = kSum ? a.row_sum + j : nullptr;
  const size_t left = a.p ? a.dims : 0;
  if (left == 0) {
    if constexpr (kSum) MirrorDots<0, true>(d, w, block_stride, begin, a.rows, a.y, a.ldy, nullptr, a.ldp, sum);
    return;
  }
  for (size_t kk = 0; kk < left;) {
    const size_t group = std::min(left - kk, kDotGroup);
    const double* y = a.y + kk * a.ldy;
    double* out = a.p + j + kk * a.ldp;
    WithGroup<1, kDotGroup>(group, [&](auto size) {
      constexpr int K = decltype(size)::value;
      if (kk == 0) {
        MirrorDots<K, kSum>(d, w, block_stride, begin, a.rows, y, a.ldy, out, a.ldp, sum);
      } else {
        MirrorDots<K, false>(d, w, block_stride, begin, a.rows, y, a.ldy, out, a.ldp, nullptr);
      }
    });
    kk += group;
  }
}

void PairMirrorKernel(const PairMirrorArgs& args) {
  const PairMirrorArgs a = args;
  const DM d;
  const size_t block_stride = kPairRowAlign * a.cols;
  for (size_t j = 0; j < a.cols; ++j) {
    const size_t begin = (j / kPairRowAlign + 1) * kPairRowAlign;
    if (begin >= a.rows) continue;
    const double* w = a.w + begin * a.cols + j * kPairRowAlign;  // W(begin, j)
    if (a.row_sum) {
      MirrorColumn<true>(d, a, w, block_stride, begin, j);
    } else {
      MirrorColumn<false>(d, a, w, block_stride, begin, j);
    }
  }
}

// AM's columns l0 .. l0 + K for the chunk at row r0, K independent sums over k (in order), and
// their terms of quad (in l's order).
template <int K>
HWY_INLINE void RowProductGroup(D d, const PairRowProductArgs& a, size_t r0, size_t l0, V* quad) {
  V acc[K];
  for (int q = 0; q < K; ++q) acc[q] = hn::Zero(d);
  for (size_t k = 0; k < a.dims; ++k) {
    const V ak = hn::LoadU(d, a.a + r0 + k * a.lda);
    for (int q = 0; q < K; ++q)
      acc[q] = hn::MulAdd(ak, hn::Set(d, a.m[k + (l0 + static_cast<size_t>(q)) * a.dims]), acc[q]);
  }
  for (int q = 0; q < K; ++q) {
    const size_t l = l0 + static_cast<size_t>(q);
    if (a.am) hn::StoreU(acc[q], d, a.am + r0 + l * a.ldam);
    *quad = hn::MulAdd(acc[q], hn::LoadU(d, a.a + r0 + l * a.lda), *quad);
  }
}

void PairRowProductsKernel(const PairRowProductArgs& args) {
  const PairRowProductArgs a = args;
  const D d;
  for (size_t r0 = 0; r0 < a.rows; r0 += hn::Lanes(d)) {
    V quad = hn::Zero(d);
    for (size_t l = 0; l < a.dims;) {
      const size_t group = std::min(a.dims - l, kLargestGroup);
      WithGroup<1, kLargestGroup>(group,
                                  [&](auto size) { RowProductGroup<decltype(size)::value>(d, a, r0, l, &quad); });
      l += group;
    }
    hn::StoreU(quad, d, a.quad + r0);
  }
}

// Up to kDotGroup of out's columns per pass over Z's column k: one load of Z serves them all.
template <int K>
HWY_INLINE void ColumnDots(DM d, const PairColumnDotArgs& a, size_t k, size_t l0) {
  VM acc[K][kMirrorVectors];
  for (int q = 0; q < K; ++q) {
    for (size_t m = 0; m < kMirrorVectors; ++m) acc[q][m] = hn::Zero(d);
  }
  const double* z = a.z + k * a.ldz;
  for (size_t i = 0; i < a.rows; i += kPairRowAlign) {
    for (size_t m = 0; m < kMirrorVectors; ++m) {
      const size_t r = i + m * kMirrorLanes;
      const VM zv = hn::LoadU(d, z + r);
      for (int q = 0; q < K; ++q) {
        acc[q][m] = hn::MulAdd(zv, hn::LoadU(d, a.w + r + (l0 + static_cast<size_t>(q)) * a.ldw), acc[q][m]);
      }
    }
  }
  for (int q = 0; q < K; ++q) a.out[k + (l0 + static_cast<size_t>(q)) * a.dims] = ReducePartialSums(d, acc[q]);
}

void PairColumnDotsKernel(const PairColumnDotArgs& args) {
  const PairColumnDotArgs a = args;
  const DM d;
  for (size_t k = 0; k < a.dims; ++k) {
    for (size_t l = 0; l < a.dims;) {
      const size_t group = std::min(a.dims - l, kDotGroup);
      WithGroup<1, kDotGroup>(group, [&](auto size) { ColumnDots<decltype(size)::value>(d, a, k, l); });
      l += group;
    }
  }
}

void PairScaledRowsKernel(const PairScaledRowsArgs& args) {
  const PairScaledRowsArgs a = args;
  const D d;
  const V two = hn::Set(d, 2.0);
  for (size_t l = 0; l < a.dims; ++l) {
    const double* z = a.z + l * a.ldz;
    double* out = a.out + l * a.ldo;
    for (size_t i = 0; i < a.rows; i += hn::Lanes(d)) {
      const V rho = hn::LoadU(d, a.rho + i), zi = hn::LoadU(d, z + i);
      const V v = a.p ? hn::MulAdd(rho, zi, hn::Mul(two, hn::LoadU(d, a.p + i + l * a.ldp))) : hn::Mul(rho, zi);
      hn::StoreU(v, d, out + i);
    }
  }
}

const char* KernelTargetName() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace safepilco::core
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace safepilco::core {

HWY_EXPORT(PairBlockKernel);
HWY_EXPORT(PairMirrorKernel);
HWY_EXPORT(PairRowProductsKernel);
HWY_EXPORT(PairColumnDotsKernel);
HWY_EXPORT(PairScaledRowsKernel);
HWY_EXPORT(KernelTargetName);

void pair_block(const PairBlockArgs& args) { HWY_DYNAMIC_DISPATCH(PairBlockKernel)(args); }

void pair_mirror(const PairMirrorArgs& args) { HWY_DYNAMIC_DISPATCH(PairMirrorKernel)(args); }

void pair_row_products(const PairRowProductArgs& args) { HWY_DYNAMIC_DISPATCH(PairRowProductsKernel)(args); }

void pair_column_dots(const PairColumnDotArgs& args) { HWY_DYNAMIC_DISPATCH(PairColumnDotsKernel)(args); }

void pair_scaled_rows(const PairScaledRowsArgs& args) { HWY_DYNAMIC_DISPATCH(PairScaledRowsKernel)(args); }

const char* pair_block_target() { return HWY_DYNAMIC_DISPATCH(KernelTargetName)(); }

void reduce_column_sums(const double* col_sum, std::size_t cols, double* sum) {
  for (std::size_t j = 0; j < cols; ++j) sum[j] = sum_of_partials(col_sum + j * kPairRowAlign);
}

}  // namespace safepilco::core
#endif  // HWY_ONCE
