// The dense kernels (GP fitting's kernel matrix, Cholesky factor, triangular inverse, L'L and the
// NLML gradient's sums) in both of their builds, against their definitions, and the run-time
// choice between the builds.
#include "dense_kernels.h"

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "fd_check.h"
#include "safepilco/envs/random.h"

namespace safepilco::core::dense {
namespace {

Eigen::MatrixXd random_matrix(Eigen::Index rows, Eigen::Index cols, std::uint64_t seed) {
  envs::Rng rng(seed);
  return core::testing::random_matrix(rows, cols, rng);
}

// Symmetric positive definite (fd_check.h's, scaled to order 1).
Eigen::MatrixXd spd_matrix(Eigen::Index n, std::uint64_t seed) {
  envs::Rng rng(seed);
  return core::testing::random_spd(n, rng, 1.0);
}

bool cpu_has_avx2_fma() { return (hwy::SupportedTargets() & ((HWY_AVX2 << 1) - 1)) != 0; }

// The builds this CPU can run.
std::vector<const DenseKernels*> runnable_builds() {
  std::vector<const DenseKernels*> builds = {&kBaselineDenseKernels};
  if (cpu_has_avx2_fma()) builds.push_back(&kAvx2FmaDenseKernels);
  return builds;
}

constexpr Eigen::Index kSizes[] = {1, 5, 64, 65, 150, 300};

TEST(DenseKernels, SeKernelIsItsFormula) {
  for (const DenseKernels* k : runnable_builds()) {
    for (const Eigen::Index dims : {1, 3, 10}) {
      const Eigen::MatrixXd a = 2.0 * random_matrix(37, dims, 1), b = 2.0 * random_matrix(29, dims, 2);
      Eigen::MatrixXd got(37, 29);
      k->se_kernel(a.data(), 37, b.data(), 29, dims, 1.7, got.data());
      for (Eigen::Index i = 0; i < 37; ++i) {
        for (Eigen::Index j = 0; j < 29; ++j) {
          const double want = 1.7 * std::exp(-0.5 * (a.row(i) - b.row(j)).squaredNorm());
          ASSERT_NEAR(got(i, j), want, 1e-14) << k->instruction_set << " dims " << dims << " " << i << "," << j;
        }
      }
      // The same point gives sf2 exactly where rounding would put |a|^2 + |a|^2 - 2 a.a below 0.
      Eigen::MatrixXd same(37, 37);
      k->se_kernel(a.data(), 37, a.data(), 37, dims, 1.7, same.data());
      for (Eigen::Index i = 0; i < 37; ++i) ASSERT_LE(same(i, i), 1.7) << k->instruction_set;
    }
  }
}

TEST(DenseKernels, CholeskyFactorReproducesTheMatrix) {
  for (const DenseKernels* k : runnable_builds()) {
    for (const Eigen::Index n : kSizes) {
      const Eigen::MatrixXd A = spd_matrix(n, 3);
      Eigen::MatrixXd L = A;
      ASSERT_TRUE(k->cholesky_lower(L.data(), n)) << k->instruction_set << " n " << n;
      L.triangularView<Eigen::StrictlyUpper>().setZero();
      EXPECT_LT((L * L.transpose() - A).cwiseAbs().maxCoeff(), 1e-13) << k->instruction_set << " n " << n;
    }
  }
}

TEST(DenseKernels, CholeskyRefusesWhatIsNotPositiveDefinite) {
  for (const DenseKernels* k : runnable_builds()) {
    for (const Eigen::Index n : {3, 100}) {
      Eigen::MatrixXd A = spd_matrix(n, 4);
      A(n - 1, n - 1) = -1.0;  // the last pivot is negative
      EXPECT_FALSE(k->cholesky_lower(A.data(), n)) << k->instruction_set << " n " << n;
    }
  }
}

TEST(DenseKernels, TriangularInverseAndGramAreTheirDefinitions) {
  for (const DenseKernels* k : runnable_builds()) {
    for (const Eigen::Index n : kSizes) {
      Eigen::MatrixXd L = spd_matrix(n, 5).llt().matrixL();
      const Eigen::MatrixXd original = L;
      L.triangularView<Eigen::StrictlyUpper>().setConstant(7.0);  // must stay untouched
      k->invert_lower(L.data(), n);
      for (Eigen::Index j = 1; j < n; ++j) {
        for (Eigen::Index i = 0; i < j; ++i)
          ASSERT_EQ(L(i, j), 7.0) << k->instruction_set << " the upper part is untouched";
      }
      L.triangularView<Eigen::StrictlyUpper>().setZero();
      EXPECT_LT((original * L - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff(), 1e-11)
          << k->instruction_set << " n " << n;

      Eigen::MatrixXd W = Eigen::MatrixXd::Constant(n, n, 7.0);
      k->lower_gram(original.data(), W.data(), n);
      const Eigen::MatrixXd want = original.transpose() * original;
      for (Eigen::Index j = 0; j < n; ++j) {
        for (Eigen::Index i = 0; i < n; ++i) {
          if (i >= j) {
            ASSERT_NEAR(W(i, j), want(i, j), 1e-13 * (1.0 + std::abs(want(i, j)))) << k->instruction_set;
          } else {
            ASSERT_EQ(W(i, j), 7.0) << k->instruction_set << " the upper part is untouched";
          }
        }
      }
    }
  }
}

TEST(DenseKernels, NlmlGradientSumsAreTheirDefinition) {
  for (const DenseKernels* k : runnable_builds()) {
    for (const Eigen::Index n : kSizes) {
      for (const Eigen::Index dims : {1, 10}) {
        const Eigen::MatrixXd W = spd_matrix(n, 7), K = spd_matrix(n, 8), xs = random_matrix(n, dims, 9);
        const Eigen::VectorXd alpha = random_matrix(n, 1, 10);
        Eigen::MatrixXd w = W;
        w.triangularView<Eigen::StrictlyUpper>().setConstant(NAN);  // only the lower triangle is read
        Eigen::MatrixXd got(n, dims + 1);
        k->nlml_gradient_sums(w.data(), K.data(), alpha.data(), xs.data(), n, dims, got.data());
        const Eigen::MatrixXd G = (W - alpha * alpha.transpose()).cwiseProduct(K);
        Eigen::MatrixXd want(n, dims + 1);
        want << G * xs, G.rowwise().sum();
        const double scale = G.cwiseAbs().maxCoeff() * static_cast<double>(n);
        EXPECT_LT((got - want).cwiseAbs().maxCoeff(), 1e-14 * scale) << k->instruction_set << " n " << n;
      }
    }
  }
}

TEST(DenseKernels, TheTwoBuildsAgreeWithinRounding) {
  if (!cpu_has_avx2_fma()) GTEST_SKIP() << "this CPU runs only the baseline build";
  const Eigen::Index n = 300;
  Eigen::MatrixXd base = spd_matrix(n, 6), avx = base;
  ASSERT_TRUE(kBaselineDenseKernels.cholesky_lower(base.data(), n));
  ASSERT_TRUE(kAvx2FmaDenseKernels.cholesky_lower(avx.data(), n));
  EXPECT_LT((base - avx).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_NE(base, avx) << "FMA and Eigen's AVX2 blocking round differently: is the AVX2 build AVX2 code?";
}

TEST(DenseKernels, HostMatricesLieOnTheAvx2BuildsBoundaries) {
  // The AVX2 build splits its loops at 32-byte boundaries: its bytes are reproducible only if every
  // matrix handed to it starts on one (EIGEN_MAX_ALIGN_BYTES=64 for every host target).
  for (const Eigen::Index rows : {1, 3, 7, 150}) {
    std::vector<Eigen::MatrixXd> live;  // kept, so that each lands somewhere else on the heap
    for (Eigen::Index cols : {1, 5, 9}) {
      live.emplace_back(rows, cols);
      EXPECT_EQ(reinterpret_cast<std::uintptr_t>(live.back().data()) % 64, 0u) << rows << " x " << cols;
    }
  }
}

TEST(DenseKernels, DispatchFollowsTheInstructionSetHighwayPicks) {
  // The targets Highway compiled (HWY_TARGETS, the same default in dense_kernels_dispatch.cc) that
  // this CPU runs; forcing one that was not compiled would fall back to the baseline.
  const auto runnable = static_cast<uint64_t>(hwy::SupportedTargets()) & static_cast<uint64_t>(HWY_TARGETS);
  for (uint64_t bit = 1; bit != 0; bit <<= 1) {
    if (!(runnable & bit)) continue;
    hwy::SetSupportedTargetsForTest(static_cast<int64_t>(bit));
    const bool avx2_or_better = bit <= static_cast<uint64_t>(HWY_AVX2);
    EXPECT_STREQ(dense_kernels().instruction_set, avx2_or_better ? "AVX2+FMA" : "baseline")
        << hwy::TargetName(static_cast<int64_t>(bit));
  }
  hwy::SetSupportedTargetsForTest(0);
  EXPECT_STREQ(dense_kernels().instruction_set, cpu_has_avx2_fma() ? "AVX2+FMA" : "baseline");
}

}  // namespace
}  // namespace safepilco::core::dense
