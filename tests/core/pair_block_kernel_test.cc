// The vector pair kernel against a scalar reference, on every instruction set this CPU runs
// (Highway's test hook forces each in turn), and std::exp's behaviour at the edges.
#include "pair_block_kernel.h"

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace safepilco::core {
namespace {

// Deterministic values in [-1, 1) (a fixed LCG: the same on every standard library).
std::vector<double> values(size_t count, uint64_t seed) {
  std::vector<double> v(count);
  for (double& x : v) {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    x = static_cast<double>(seed >> 11) * 0x1.0p-52 - 1.0;
  }
  return v;
}

struct Problem {
  size_t rows, cols, dims;
  std::vector<double> x, y, ea, eb, ba, bb, t;
};

Problem make_problem(size_t rows, size_t cols, size_t dims, uint64_t seed) {
  Problem p{rows,
            cols,
            dims,
            values(rows * dims, seed),
            values(cols * dims, seed + 1),
            values(rows, seed + 2),
            values(cols, seed + 3),
            values(rows, seed + 4),
            values(cols, seed + 5),
            values(rows * cols, seed + 6)};
  return p;
}

struct Result {
  std::vector<double> g, l, row_sum, p, col_sum;
};

Result run(const Problem& pr, bool with_t) {
  Result r{std::vector<double>(pr.rows * pr.cols), std::vector<double>(pr.rows * pr.cols), std::vector<double>(pr.rows),
           std::vector<double>(pr.rows * pr.dims), std::vector<double>(pr.cols)};
  std::vector<double> col_partials(pr.cols * kPairRowAlign, 0.0);
  PairBlockArgs a;
  a.rows = pr.rows;
  a.cols = pr.cols;
  a.dims = pr.dims;
  a.x = pr.x.data();
  a.ldx = pr.rows;
  a.y = pr.y.data();
  a.ldy = pr.cols;
  a.ea = pr.ea.data();
  a.eb = pr.eb.data();
  a.ba = pr.ba.data();
  a.bb = pr.bb.data();
  a.t = with_t ? pr.t.data() : nullptr;
  a.ldt = pr.rows;
  a.g = r.g.data();
  a.l = r.l.data();
  a.row_sum = r.row_sum.data();
  a.p = r.p.data();
  a.ldp = pr.rows;
  a.col_sum = col_partials.data();
  pair_block(a);
  reduce_column_sums(col_partials.data(), pr.cols, r.col_sum.data());
  return r;
}

// The definition, in long double, one element at a time.
Result reference(const Problem& pr, bool with_t) {
  Result r{std::vector<double>(pr.rows * pr.cols), std::vector<double>(pr.rows * pr.cols), std::vector<double>(pr.rows),
           std::vector<double>(pr.rows * pr.dims), std::vector<double>(pr.cols)};
  std::vector<long double> col(pr.cols, 0);
  for (size_t i = 0; i < pr.rows; ++i) {
    long double row = 0;
    std::vector<long double> p(pr.dims, 0);
    for (size_t j = 0; j < pr.cols; ++j) {
      long double e = static_cast<long double>(pr.ea[i]) + pr.eb[j];
      for (size_t k = 0; k < pr.dims; ++k) e += static_cast<long double>(pr.x[i + k * pr.rows]) * pr.y[j + k * pr.cols];
      const long double l = std::exp(e);
      long double w = static_cast<long double>(pr.ba[i]) * pr.bb[j];
      if (with_t) w -= pr.t[i + j * pr.rows];
      const long double g = l * w;
      r.l[i + j * pr.rows] = static_cast<double>(l);
      r.g[i + j * pr.rows] = static_cast<double>(g);
      row += g;
      col[j] += g;
      for (size_t k = 0; k < pr.dims; ++k) p[k] += g * pr.y[j + k * pr.cols];
    }
    r.row_sum[i] = static_cast<double>(row);
    for (size_t k = 0; k < pr.dims; ++k) r.p[i + k * pr.rows] = static_cast<double>(p[k]);
  }
  for (size_t j = 0; j < pr.cols; ++j) r.col_sum[j] = static_cast<double>(col[j]);
  return r;
}

// Sums are compared relative to the sum of magnitudes that formed them (cancellation).
void expect_close(const Result& got, const Result& want, const Problem& pr, const std::string& what) {
  for (size_t e = 0; e < got.g.size(); ++e) {
    ASSERT_NEAR(got.l[e], want.l[e], 2e-15 * std::abs(want.l[e]) * static_cast<double>(1 + pr.dims))
        << what << " L " << e;
    ASSERT_NEAR(got.g[e], want.g[e], 5e-15 * std::abs(want.l[e]) * static_cast<double>(1 + pr.dims))
        << what << " G " << e;
  }
  double scale = 0;
  for (double l : want.l) scale = std::max(scale, std::abs(l));
  for (size_t i = 0; i < pr.rows; ++i) {
    ASSERT_NEAR(got.row_sum[i], want.row_sum[i], 1e-14 * scale * static_cast<double>(pr.cols)) << what << " row " << i;
    for (size_t k = 0; k < pr.dims; ++k) {
      ASSERT_NEAR(got.p[i + k * pr.rows], want.p[i + k * pr.rows], 1e-14 * scale * static_cast<double>(pr.cols))
          << what << " P " << i << "," << k;
    }
  }
  for (size_t j = 0; j < pr.cols; ++j) {
    ASSERT_NEAR(got.col_sum[j], want.col_sum[j], 1e-14 * scale * static_cast<double>(pr.rows)) << what << " col " << j;
  }
}

bool same_bytes(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// Runs f once on each instruction set the CPU supports, forced in turn, keyed by its name.
template <class F>
auto on_every_target(const F& f) {
  std::map<std::string, decltype(f())> by_target;
  const auto supported = static_cast<uint64_t>(hwy::SupportedTargets());
  for (uint64_t bit = 1; bit != 0; bit <<= 1) {
    if (!(supported & bit)) continue;
    hwy::SetSupportedTargetsForTest(static_cast<int64_t>(bit));
    by_target[pair_block_target()] = f();
  }
  hwy::SetSupportedTargetsForTest(0);
  return by_target;
}

// The results of the instruction sets with FMA (they must agree to the byte).
template <class R>
std::vector<const R*> fma_results(const std::map<std::string, R>& by_target) {
  std::vector<const R*> fma;
  for (const char* name : {"AVX2", "AVX3", "AVX3_DL"}) {
    if (by_target.count(name)) fma.push_back(&by_target.at(name));
  }
  return fma;
}

// Each instruction set the CPU supports, forced in turn, with the kernel's own name for it.
std::map<std::string, Result> run_on_every_target(const Problem& pr, bool with_t) {
  return on_every_target([&] { return run(pr, with_t); });
}

TEST(PairBlockKernel, AgreesWithTheDefinitionOnEveryInstructionSet) {
  for (size_t dims : {1u, 2u, 3u, 4u, 5u, 7u, 10u, 33u}) {  // 33: more groups than a small array holds
    const Problem pr = make_problem(16, 37, dims, 40 + dims);
    for (bool with_t : {false, true}) {
      const Result want = reference(pr, with_t);
      const auto by_target = run_on_every_target(pr, with_t);
      ASSERT_TRUE(by_target.count("SCALAR")) << "the portable fallback runs everywhere";
      ASSERT_TRUE(by_target.count(pair_block_target())) << "and so does the one dispatch picks";
      for (const auto& [name, got] : by_target) {
        expect_close(got, want, pr, name + " dims " + std::to_string(dims) + (with_t ? " with T" : ""));
      }
    }
  }
}

TEST(PairBlockKernel, InstructionSetsWithFmaGiveTheSameBytes) {
  const Problem pr = make_problem(24, 50, 10, 7);
  const auto by_target = run_on_every_target(pr, true);
  const std::vector<const Result*> fma = fma_results(by_target);
  if (fma.size() < 2) GTEST_SKIP() << "fewer than two FMA instruction sets on this CPU";
  for (const Result* r : fma) {
    EXPECT_TRUE(same_bytes(r->g, fma[0]->g));
    EXPECT_TRUE(same_bytes(r->l, fma[0]->l));
    EXPECT_TRUE(same_bytes(r->row_sum, fma[0]->row_sum));
    EXPECT_TRUE(same_bytes(r->p, fma[0]->p));
    EXPECT_TRUE(same_bytes(r->col_sum, fma[0]->col_sum));
  }
}

TEST(PairBlockKernel, ColumnSumsAddUpOverRowBlocks) {
  // pair_forward calls the kernel once per block of kPairRowAlign rows; the partial sums it adds
  // to must give the bytes of one call over all rows.
  const Problem pr = make_problem(32, 29, 5, 17);
  const Result whole = run(pr, false);
  std::vector<double> partials(pr.cols * kPairRowAlign, 0.0), g(kPairRowAlign * pr.cols), row_sum(pr.rows);
  for (size_t i0 = 0; i0 < pr.rows; i0 += kPairRowAlign) {
    PairBlockArgs a;
    a.rows = kPairRowAlign;
    a.cols = pr.cols;
    a.dims = pr.dims;
    a.x = pr.x.data() + i0;
    a.ldx = pr.rows;
    a.y = pr.y.data();
    a.ldy = pr.cols;
    a.ea = pr.ea.data() + i0;
    a.eb = pr.eb.data();
    a.ba = pr.ba.data() + i0;
    a.bb = pr.bb.data();
    a.g = g.data();
    a.row_sum = row_sum.data() + i0;
    a.col_sum = partials.data();
    pair_block(a);
  }
  std::vector<double> col(pr.cols);
  reduce_column_sums(partials.data(), pr.cols, col.data());
  EXPECT_TRUE(same_bytes(col, whole.col_sum));
  EXPECT_TRUE(same_bytes(row_sum, whole.row_sum));
}

// Within the range where exp is a normal number, within 1 ulp of the exact value (long double).
TEST(PairBlockKernel, ExpIsWithinOneUlpOverItsRange) {
  const size_t rows = 8 * 2048;
  std::vector<double> ea(rows);
  const std::vector<double> u = values(rows, 5);
  for (size_t i = 0; i < rows; ++i) ea[i] = 1.0 + (u[i] + 1.0) * 0.5 * (706.0 - -708.0) - 709.0;
  ea[0] = -708.0;
  ea[1] = 706.0;
  for (size_t i = 2; i < 64; ++i) ea[i] = u[i] * 0.35;  // |r| up to ln 2 / 2 around k = 0
  Problem pr{rows, 1, 1, std::vector<double>(rows, 0.0), {0.0}, ea, {0.0}, std::vector<double>(rows, 1.0), {1.0}, {}};
  const auto by_target = run_on_every_target(pr, false);
  for (const auto& [name, r] : by_target) {
    double worst = 0.0;
    for (size_t i = 0; i < rows; ++i) {
      const long double exact = std::exp(static_cast<long double>(ea[i]));
      const double ulp = std::nextafter(static_cast<double>(exact), HUGE_VAL) - static_cast<double>(exact);
      worst = std::max(worst, static_cast<double>(std::abs(static_cast<long double>(r.l[i]) - exact) / ulp));
    }
    EXPECT_LE(worst, 1.0) << name << ": largest error in ulps";
  }
}

TEST(PairBlockKernel, ExpBehavesAsStdExpAtTheEdges) {
  // One column; the exponent of row i is ea[i] (x = 0, eb = 0), weights 1.
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<double> ea = {nan, 710.0, 706.5, -1000.5, -inf, 0.0, 1.0, -708.5};
  Problem pr{8, 1, 1, std::vector<double>(8, 0.0), {0.0}, ea, {0.0}, std::vector<double>(8, 1.0), {1.0}, {}};
  const auto by_target = run_on_every_target(pr, false);
  for (const auto& [name, r] : by_target) {
    EXPECT_TRUE(std::isnan(r.l[0])) << name;
    EXPECT_EQ(r.l[1], inf) << name;
    EXPECT_EQ(r.l[2], inf) << name << ": beyond Highway's range, stated as +inf";
    EXPECT_EQ(r.l[3], 0.0) << name;
    EXPECT_EQ(r.l[4], 0.0) << name << ": padding rows (exponent -inf) add nothing";
    EXPECT_EQ(r.l[5], 1.0) << name;
    EXPECT_NEAR(r.l[6], std::exp(1.0), 2.3e-16 * std::exp(1.0)) << name;
    EXPECT_EQ(r.l[7], 0.0) << name << ": below -708, 0 (std::exp: at most 3e-308)";
    EXPECT_TRUE(std::isnan(r.row_sum[0])) << name << ": a NaN reaches the sums";
  }
}

TEST(PairBlockKernel, PaddingRowsAddNothing) {
  Problem pr = make_problem(16, 20, 3, 11);
  for (size_t i = 11; i < 16; ++i) {  // rows 11..15 are padding: exponent -inf, weight 0, T 0
    pr.ea[i] = -std::numeric_limits<double>::infinity();
    pr.ba[i] = 0.0;
    for (size_t k = 0; k < 3; ++k) pr.x[i + k * 16] = 0.0;
    for (size_t j = 0; j < 20; ++j) pr.t[i + j * 16] = 0.0;
  }
  const Result r = run(pr, true);
  for (size_t i = 11; i < 16; ++i) {
    EXPECT_EQ(r.row_sum[i], 0.0);
    for (size_t j = 0; j < 20; ++j) EXPECT_EQ(r.g[i + j * 16], 0.0);
    for (size_t k = 0; k < 3; ++k) EXPECT_EQ(r.p[i + k * 16], 0.0);
  }
}

// pair_mirror: W in row blocks of 8 (block i0 at i0 * cols, ld 8), sums over the blocks below
// column j's; row_sum and P start non-zero (the mirror adds).
struct MirrorResult {
  std::vector<double> row_sum, p;
};

MirrorResult run_mirror(const std::vector<double>& w, const std::vector<double>& y, size_t rows, size_t cols,
                        size_t dims) {
  MirrorResult r{values(cols, 91), values(cols * dims, 92)};
  PairMirrorArgs a;
  a.rows = rows;
  a.cols = cols;
  a.dims = dims;
  a.w = w.data();
  a.y = y.data();
  a.ldy = rows;
  a.row_sum = r.row_sum.data();
  a.p = r.p.data();
  a.ldp = cols;
  pair_mirror(a);
  return r;
}

TEST(PairMirror, AgreesWithTheDefinitionAndFmaInstructionSetsGiveTheSameBytes) {
  for (size_t dims : {1u, 2u, 3u, 4u, 5u, 10u, 17u}) {  // 17: two passes on AVX-512 too
    const size_t rows = 40, cols = 37;                  // 5 row blocks; the last block's columns have no rows below
    const std::vector<double> w = values(rows * cols, 93 + dims), y = values(rows * dims, 94 + dims);
    const MirrorResult start = run_mirror(std::vector<double>(rows * cols, 0.0), y, rows, cols, dims);
    const auto by_target = on_every_target([&] { return run_mirror(w, y, rows, cols, dims); });
    for (const auto& [name, r] : by_target) {
      for (size_t j = 0; j < cols; ++j) {
        long double sum = start.row_sum[j];
        std::vector<long double> p(dims);
        for (size_t k = 0; k < dims; ++k) p[k] = start.p[j + k * cols];
        for (size_t i = (j / 8 + 1) * 8; i < rows; ++i) {
          const double wij = w[(i / 8) * 8 * cols + j * 8 + i % 8];
          sum += wij;
          for (size_t k = 0; k < dims; ++k) p[k] += static_cast<long double>(wij) * y[i + k * rows];
        }
        ASSERT_NEAR(r.row_sum[j], static_cast<double>(sum), 1e-15 * rows) << name << " dims " << dims << " col " << j;
        for (size_t k = 0; k < dims; ++k) {
          ASSERT_NEAR(r.p[j + k * cols], static_cast<double>(p[k]), 1e-15 * rows)
              << name << " dims " << dims << " P " << j << "," << k;
        }
      }
    }
    const std::vector<const MirrorResult*> fma = fma_results(by_target);
    for (const MirrorResult* r : fma) {
      EXPECT_TRUE(same_bytes(r->row_sum, fma[0]->row_sum)) << "dims " << dims;
      EXPECT_TRUE(same_bytes(r->p, fma[0]->p)) << "dims " << dims;
    }
  }
}

TEST(PairRowProducts, AgreeWithTheDefinitionAndFmaInstructionSetsGiveTheSameBytes) {
  const size_t rows = 24, lda = 27;         // A's leading dimension larger than its rows
  for (size_t dims : {1u, 3u, 10u, 17u}) {  // 17: two groups on every target
    const std::vector<double> a = values(lda * dims, 61 + dims), m = values(dims * dims, 62 + dims);
    const auto by_target = on_every_target([&] {
      std::vector<double> am(rows * dims), quad(rows);
      PairRowProductArgs args;
      args.rows = rows;
      args.dims = dims;
      args.a = a.data();
      args.lda = lda;
      args.m = m.data();
      args.am = am.data();
      args.ldam = rows;
      args.quad = quad.data();
      pair_row_products(args);
      am.insert(am.end(), quad.begin(), quad.end());
      return am;  // AM, then quad
    });
    for (const auto& [name, got] : by_target) {
      for (size_t i = 0; i < rows; ++i) {
        long double quad = 0;
        for (size_t l = 0; l < dims; ++l) {
          long double v = 0;
          for (size_t k = 0; k < dims; ++k) v += static_cast<long double>(a[i + k * lda]) * m[k + l * dims];
          ASSERT_NEAR(got[i + l * rows], static_cast<double>(v), 1e-15 * dims) << name << " AM " << i << "," << l;
          quad += v * a[i + l * lda];
        }
        ASSERT_NEAR(got[rows * dims + i], static_cast<double>(quad), 1e-15 * dims * dims) << name << " quad " << i;
      }
    }
    const std::vector<const std::vector<double>*> fma = fma_results(by_target);
    for (const std::vector<double>* r : fma) EXPECT_TRUE(same_bytes(*r, *fma[0])) << "dims " << dims;
  }
}

TEST(PairColumnDots, AgreeWithTheDefinitionAndFmaInstructionSetsGiveTheSameBytes) {
  const size_t rows = 40;
  for (size_t dims : {1u, 3u, 5u, 10u, 17u}) {  // groups of four columns and the rest; 17: two passes on AVX-512
    const std::vector<double> z = values(rows * dims, 71 + dims), w = values(rows * dims, 72 + dims);
    const auto by_target = on_every_target([&] {
      std::vector<double> out(dims * dims);
      PairColumnDotArgs args;
      args.rows = rows;
      args.dims = dims;
      args.z = z.data();
      args.ldz = rows;
      args.w = w.data();
      args.ldw = rows;
      args.out = out.data();
      pair_column_dots(args);
      return out;
    });
    for (const auto& [name, got] : by_target) {
      for (size_t k = 0; k < dims; ++k) {
        for (size_t l = 0; l < dims; ++l) {
          long double dot = 0;
          for (size_t i = 0; i < rows; ++i) dot += static_cast<long double>(z[i + k * rows]) * w[i + l * rows];
          ASSERT_NEAR(got[k + l * dims], static_cast<double>(dot), 1e-15 * rows) << name << " " << k << "," << l;
        }
      }
    }
    const std::vector<const std::vector<double>*> fma = fma_results(by_target);
    for (const std::vector<double>* r : fma) EXPECT_TRUE(same_bytes(*r, *fma[0])) << "dims " << dims;
  }
}

TEST(PairScaledRows, AgreeWithTheDefinitionAndFmaInstructionSetsGiveTheSameBytes) {
  const size_t rows = 24, ld = 27;  // leading dimensions larger than the rows
  for (const bool with_p : {false, true}) {
    const size_t dims = 5;
    const std::vector<double> rho = values(rows, 81), z = values(ld * dims, 82), p = values(ld * dims, 83);
    const auto by_target = on_every_target([&] {
      std::vector<double> out(ld * dims, 7.0);
      PairScaledRowsArgs args;
      args.rows = rows;
      args.dims = dims;
      args.rho = rho.data();
      args.z = z.data();
      args.ldz = ld;
      args.p = with_p ? p.data() : nullptr;
      args.ldp = ld;
      args.out = out.data();
      args.ldo = ld;
      pair_scaled_rows(args);
      return out;
    });
    for (const auto& [name, got] : by_target) {
      for (size_t l = 0; l < dims; ++l) {
        for (size_t i = 0; i < ld; ++i) {
          const size_t e = i + l * ld;
          if (i >= rows) {
            ASSERT_EQ(got[e], 7.0) << name << ": rows past `rows` untouched";
            continue;
          }
          const long double want = static_cast<long double>(rho[i]) * z[e] + (with_p ? 2.0L * p[e] : 0.0L);
          ASSERT_NEAR(got[e], static_cast<double>(want), 1e-15) << name << " " << i << "," << l;
        }
      }
    }
    const std::vector<const std::vector<double>*> fma = fma_results(by_target);
    for (const std::vector<double>* r : fma) EXPECT_TRUE(same_bytes(*r, *fma[0])) << "with P " << with_p;
  }
}

TEST(PairBlockKernel, NamesTheInstructionSetItRunsWith) {
  const std::string name = pair_block_target();
  EXPECT_FALSE(name.empty());
  EXPECT_NE(name, "Unknown");
}

}  // namespace
}  // namespace safepilco::core
