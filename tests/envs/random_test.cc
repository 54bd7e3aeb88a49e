// Our RNG: the specified engine and our own distributions, reproducible everywhere.
#include "safepilco/envs/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <set>

namespace safepilco::envs {
namespace {

TEST(Rng, EngineIsTheStandardMt19937_64) {
  std::mt19937_64 reference;  // default seed 5489; the standard fixes its 10000th output
  reference.discard(9999);
  EXPECT_EQ(reference(), 9981545732273789042ull);
  Rng rng(5489);
  std::mt19937_64 engine(5489);
  EXPECT_EQ(rng.uniform(), static_cast<double>(engine() >> 11) * 0x1.0p-53);
}

TEST(Rng, SameSeedSameDraws) {
  Rng a(7);
  Rng b(7);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(a.uniform(), b.uniform());
    EXPECT_EQ(a.normal(), b.normal());
  }
  a.normal();  // leaves a spare variate; re-seeding must drop it
  a.seed(3);
  b.seed(3);
  EXPECT_EQ(a.normal(), b.normal());
}

TEST(Rng, UniformAndNormalMoments) {
  Rng rng(11);
  const int n = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    su2 += u * u;
    const double z = rng.normal();
    sn += z;
    sn2 += z * z;
  }
  EXPECT_NEAR(su / n, 0.5, 0.003);
  EXPECT_NEAR(su2 / n - 0.25, 1.0 / 12.0 - 0.0, 0.003);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(sn2 / n, 1.0, 0.01);
}

// The one seed derivation of the trainer: pinned, because the run directories, checkpoints and
// the committed results were all drawn from it (a changed mixer would change every run).
TEST(DeriveSeed, IsSplitMix64OfSeedStreamAndCounter) {
  EXPECT_EQ(derive_seed(0, 0, 0), 2558736989570252433ull);
  EXPECT_EQ(derive_seed(42, 5, 3), 15345549219051650866ull);
  EXPECT_EQ(derive_seed(42, 3, 5), 12302067199568664095ull);  // stream and counter do not commute
}

TEST(DeriveSeed, NeighbouringStreamsAndCountersGetDistinctSeeds) {
  std::set<std::uint64_t> seeds;
  for (std::uint64_t stream = 0; stream < 16; ++stream)
    for (std::uint64_t counter = 0; counter < 64; ++counter) seeds.insert(derive_seed(7, stream, counter));
  EXPECT_EQ(seeds.size(), 16u * 64u);
  EXPECT_NE(derive_seed(7, 1, 0), derive_seed(8, 1, 0));
}

TEST(Rng, SampleBox) {
  Rng rng(1);
  const Box box{Eigen::Vector2d(-1.0, 2.0), Eigen::Vector2d(1.0, 3.0)};
  for (int i = 0; i < 1000; ++i) EXPECT_TRUE(box.contains(rng.sample(box)));
  const Box open{Eigen::Vector2d(-1.0, -std::numeric_limits<double>::infinity()), Eigen::Vector2d(1.0, 0.0)};
  EXPECT_THROW(rng.sample(open), std::invalid_argument);
}

}  // namespace
}  // namespace safepilco::envs
