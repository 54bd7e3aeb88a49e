// The diagonal pairs (a == b) of gp0 / gp2 moment matching computed once per pair of row blocks
// and mirrored, against the full computation of every element: the same quantities within a
// stated tolerance, on random problems with block-aligned and ragged n; and the matcher's results
// the same bytes for any thread count.
#include "moment_matching_pair.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "problems.h"
#include "safepilco/core/moment_matching.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace safepilco::core::testing {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// Mirroring sums the same terms in another order, so each result may differ by rounding: a few
// ulps of the sum of the magnitudes of the terms. The terms G(i, j) cancel (gp0's trace term,
// large beta), so the bound scales with kappa = sum |G(i, j)| / |sum G(i, j)| (the sum of
// magnitudes from the same code with |beta| and -|iK|). Bounds: the sum within 1e-16 n sum |G|
// (largest seen on these problems: 3.8e-19 n sum |G|); every gradient entry within 1e-13 n kappa
// max |entry of the full result|: a gradient entry can cancel more than the sum that kappa
// measures (largest seen: 1.8e-14 n kappa max |entry|, n = 64, D = 1). A mirror that drops or
// doubles a block of terms is off by far more.
void expect_close(const MatrixXd& sym, const MatrixXd& full, double scale, const std::string& what) {
  ASSERT_EQ(sym.rows(), full.rows()) << what;
  ASSERT_EQ(sym.cols(), full.cols()) << what;
  const double tol = scale * full.cwiseAbs().maxCoeff();
  for (Index e = 0; e < full.size(); ++e) ASSERT_NEAR(sym(e), full(e), tol) << what << " entry " << e;
}

void expect_pairs_agree(Index n, Index D, GpMomentKind kind, unsigned seed) {
  envs::Rng rng(seed);
  const Index E = 3;
  const GpData data = random_gp_data(n, D, E, rng);
  const GpPosterior gp = full_gp_posterior(data.inputs, data.targets, data.hyp);
  GpPosterior magnitudes = gp;
  magnitudes.beta = gp.beta.cwiseAbs();
  const GpMomentMatcher mm(gp, kind);
  GpMomentTape tape;
  mm.forward(random_matrix(D, 1, rng, 0.5), random_spd(D, rng, 0.3), &tape);
  const bool full = kind == GpMomentKind::kFull;
  for (bool gradient : {false, true}) {
    const bool model = gradient && !full;
    for (Index a = 0; a < E; ++a) {
      const std::string what = "n " + std::to_string(n) + " D " + std::to_string(D) + (full ? " gp0" : " gp2") +
                               (gradient ? " gradient" : "") + " pair " + std::to_string(a);
      const VectorXd ik = full ? pack_row_blocks(gp.iK[static_cast<size_t>(a)]) : VectorXd();
      const VectorXd ik_abs = full ? pack_row_blocks(-gp.iK[static_cast<size_t>(a)].cwiseAbs()) : VectorXd();
      PairWorkspace ws;
      GpMomentTape::Pair by_element, mirrored, magnitude;
      setup_pair(tape, a, a, &by_element);
      mirrored = magnitude = by_element;
      pair_forward(gp, tape, a, a, full ? ik.data() : nullptr, gradient, model, /*symmetric=*/false, &ws, &by_element);
      pair_forward(gp, tape, a, a, full ? ik.data() : nullptr, gradient, model, /*symmetric=*/true, &ws, &mirrored);
      pair_forward(magnitudes, tape, a, a, full ? ik_abs.data() : nullptr, false, false, false, &ws, &magnitude);
      const double kappa = magnitude.sum / std::max(std::abs(by_element.sum), 1e-300 * magnitude.sum);
      const double scale = 1e-13 * static_cast<double>(n) * kappa;
      EXPECT_NEAR(mirrored.sum, by_element.sum, 1e-16 * static_cast<double>(n) * magnitude.sum) << what;
      if (!gradient) continue;
      const GpMomentTape::PairGradient &s = mirrored.unit, &f = by_element.unit;
      expect_close(s.dnu_sum, f.dnu_sum, scale, what + " dnu_sum");
      expect_close(s.ds, f.ds, scale, what + " ds");
      if (!model) continue;
      expect_close(s.dnu, f.dnu, scale, what + " dnu");
      expect_close(s.dbeta_a, f.dbeta_a, scale, what + " dbeta_a");
      expect_close(s.dbeta_b, f.dbeta_b, scale, what + " dbeta_b");
      expect_close(s.dinv_lambda_a, f.dinv_lambda_a, scale, what + " dinv_lambda_a");
      expect_close(s.dinv_lambda_b, f.dinv_lambda_b, scale, what + " dinv_lambda_b");
      EXPECT_NEAR(s.dlogsf_a, f.dlogsf_a, scale * std::abs(f.dlogsf_a)) << what;
      EXPECT_NEAR(s.dlogsf_b, f.dlogsf_b, scale * std::abs(f.dlogsf_b)) << what;
    }
  }
}

// n: one block, a ragged last block, block-aligned, many blocks; D: groups of 4, 2 and 1.
TEST(MomentMatchingPair, MirroredDiagonalPairsAgreeWithEveryElement) {
  for (GpMomentKind kind : {GpMomentKind::kFull, GpMomentKind::kMeanOnly}) {
    unsigned seed = 70;
    for (Index n : {5, 8, 37, 64, 131}) {
      for (Index D : {1, 3, 6}) expect_pairs_agree(n, D, kind, seed++);
    }
  }
}

#ifdef _OPENMP
TEST(MomentMatchingPair, MatcherGivesTheSameBytesWhateverTheThreadCount) {
  envs::Rng rng(77);
  const Index n = 150, D = 5, E = 4;  // large enough for the threaded path
  const GpData data = random_gp_data(n, D, E, rng);
  const GpPosterior gp = full_gp_posterior(data.inputs, data.targets, data.hyp);
  const VectorXd m = random_matrix(D, 1, rng, 0.5);
  const MatrixXd s = random_spd(D, rng, 0.3);
  const MatrixXd dS = random_matrix(E, E, rng);
  for (GpMomentKind kind : {GpMomentKind::kFull, GpMomentKind::kMeanOnly}) {
    const GpMomentMatcher mm(gp, kind);
    const auto run = [&](int threads) {
      const int saved = omp_get_max_threads();
      omp_set_num_threads(threads);
      GpMomentTape tape;
      const GpMoments g = mm.forward(m, s, &tape);
      VectorXd dm = VectorXd::Zero(D);
      MatrixXd ds = MatrixXd::Zero(D, D);
      mm.backward(tape, VectorXd(), dS, MatrixXd(), dm, ds, nullptr);
      omp_set_num_threads(saved);
      VectorXd all(g.S.size() + dm.size() + ds.size());
      all << g.S.reshaped(), dm, ds.reshaped();
      return all;
    };
    const VectorXd one = run(1), three = run(3);
    ASSERT_EQ(one.size(), three.size());
    EXPECT_EQ(std::memcmp(one.data(), three.data(), sizeof(double) * static_cast<size_t>(one.size())), 0);
  }
}
#endif

}  // namespace
}  // namespace safepilco::core::testing
