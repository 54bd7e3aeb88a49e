#include "safepilco/learn/initial_risk.h"

#include <gtest/gtest.h>

#include <cmath>

#include "safepilco/envs/random.h"
#include "safepilco/learn/gaussian.h"
#include "trainer_support.h"

namespace safepilco::learn {
namespace {

using testing::literal;
using testing::make_set;

// The shipped BAS task's start (issue 11): T_z2 ~ N(20, 0.2) against T_z2 <= 20.5.
TEST(InitialRisk, OneLiteralIsTheNormalTail) {
  Eigen::VectorXd mean = Eigen::VectorXd::Constant(7, 18.0);
  mean(1) = 20.0;
  const InitialState x0{mean, 0.2 * Eigen::MatrixXd::Identity(7, 7)};
  const SafeRegion region = make_safe_region(make_set({{literal(1, Relation::kAtMost, 0, 20.5f)}}), 7);
  const InitialRisk r = initial_risk(region, x0);
  const double expected = normal_cdf(-0.5 / std::sqrt(0.2));  // P(T_z2 > 20.5) = 0.1318
  EXPECT_NEAR(r.risk, expected, 1e-12);
  EXPECT_NEAR(r.risk, 0.1318, 1e-4);
  ASSERT_EQ(r.clause_failure.size(), 1u);
  EXPECT_NEAR(r.clause_failure[0], expected, 1e-12);
  EXPECT_NEAR(r.literal_failure[0][0], expected, 1e-12);
  EXPECT_EQ(r.worst_clause, 0);
  EXPECT_EQ(r.worst_literal, 0);
  EXPECT_FALSE(r.feasible(0.05));
  EXPECT_TRUE(r.feasible(0.2));

  // An interval: Phi differences.
  const SafeRegion inside = make_safe_region(make_set({{literal(0, Relation::kInside, 17.0f, 18.5f)}}), 7);
  const double s = std::sqrt(0.2);
  EXPECT_NEAR(initial_risk(inside, x0).risk, 1.0 - (normal_cdf(0.5 / s) - normal_cdf(-1.0 / s)), 1e-12);
}

// LinearCars' clause x0 outside [-1, 1] OR x1 outside [-1, 1] fails when both lie in the box;
// with correlated positions that is a bivariate probability, checked against sampling.
TEST(InitialRisk, TwoLiteralClauseMatchesMonteCarlo) {
  const SafeRegion region = make_safe_region(
      make_set({{literal(0, Relation::kOutside, -1.0f, 1.0f), literal(1, Relation::kOutside, -1.0f, 1.0f)}}), 2);
  Eigen::Matrix2d cov;
  cov << 0.5, 0.3, 0.3, 0.8;
  const InitialState x0{Eigen::Vector2d(0.4, -1.2), cov};
  const InitialRisk r = initial_risk(region, x0);

  envs::Rng rng(7);
  const Eigen::Matrix2d l = cov.llt().matrixL();
  const int samples = 400000;
  int both_in_box = 0;
  for (int i = 0; i < samples; ++i) {
    const double z0 = rng.normal();  // two statements: the order of the draws is fixed
    const double z1 = rng.normal();
    const Eigen::Vector2d x = x0.mean + l * Eigen::Vector2d(z0, z1);
    both_in_box += std::abs(x(0)) <= 1.0 && std::abs(x(1)) <= 1.0;
  }
  const double mc = static_cast<double>(both_in_box) / samples;
  const double se = std::sqrt(mc * (1.0 - mc) / samples);
  EXPECT_NEAR(r.risk, mc, 4.0 * se) << "standard error " << se;
  EXPECT_NEAR(r.clause_failure[0], r.risk, 1e-12);  // one clause: its failure is the risk
  // Each literal fails when its own dimension is in [-1, 1]: 1-D marginals.
  const double f0 = normal_cdf(0.6 / std::sqrt(0.5)) - normal_cdf(-1.4 / std::sqrt(0.5));
  const double f1 = normal_cdf(2.2 / std::sqrt(0.8)) - normal_cdf(0.2 / std::sqrt(0.8));
  EXPECT_NEAR(r.literal_failure[0][0], f0, 1e-12);
  EXPECT_NEAR(r.literal_failure[0][1], f1, 1e-12);
  EXPECT_EQ(r.worst_literal, f0 > f1 ? 0 : 1);
  EXPECT_LT(r.risk, std::min(f0, f1));  // an OR fails less often than any of its literals
}

TEST(InitialRisk, NamesTheClauseMostLikelyToFail) {
  const SafeRegion region = make_safe_region(
      make_set({{literal(0, Relation::kAtMost, 0, 3.0f)}, {literal(1, Relation::kAtLeast, -0.5f, 0)}}), 2);
  const InitialState x0{Eigen::Vector2d(0.0, 0.0), Eigen::Matrix2d::Identity()};
  const InitialRisk r = initial_risk(region, x0);
  EXPECT_EQ(r.worst_clause, 1);
  EXPECT_EQ(r.worst_literal, 0);
  EXPECT_NEAR(r.clause_failure[0], normal_cdf(-3.0), 1e-12);
  EXPECT_NEAR(r.clause_failure[1], normal_cdf(-0.5), 1e-12);
  // Independent dimensions: the clauses fail independently.
  EXPECT_NEAR(r.risk, 1.0 - (1.0 - normal_cdf(-3.0)) * (1.0 - normal_cdf(-0.5)), 1e-12);
}

// The CLI checks raw coordinates before any rollout, the trainer planning coordinates after
// them: per-dimension affine maps leave every probability unchanged.
TEST(InitialRisk, SameInRawAndPlanningCoordinates) {
  const SafeSet set =
      make_set({{literal(0, Relation::kOutside, -1.0f, 1.0f), literal(1, Relation::kInside, 2.0f, 4.0f)}});
  Eigen::Matrix2d cov;
  cov << 0.7, -0.2, -0.2, 0.4;
  const InitialState raw{Eigen::Vector2d(0.5, 2.5), cov};
  const Eigen::Vector2d mean(-3.0, 1.0), sd(3.5, 0.25);
  const Eigen::Matrix2d inv = sd.cwiseInverse().asDiagonal();
  const InitialState planning{((raw.mean - mean).array() / sd.array()).matrix(), inv * cov * inv};
  const InitialRisk a = initial_risk(make_safe_region(set, 2), raw);
  const InitialRisk b = initial_risk(make_safe_region(set, 2, mean, sd), planning);
  EXPECT_NEAR(a.risk, b.risk, 1e-12);
  EXPECT_NEAR(a.literal_failure[0][1], b.literal_failure[0][1], 1e-12);
}

TEST(InitialRisk, NonFiniteDistributionIsUnknownAndInfeasible) {
  const SafeRegion region = make_safe_region(make_set({{literal(0, Relation::kAtMost, 0, 1.0f)}}), 1);
  for (const InitialState& x0 :
       {InitialState{Eigen::VectorXd::Constant(1, std::nan("")), Eigen::MatrixXd::Identity(1, 1)},
        InitialState{Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Constant(1, 1, HUGE_VAL)}}) {
    const InitialRisk r = initial_risk(region, x0);
    EXPECT_TRUE(std::isnan(r.risk));
    EXPECT_FALSE(r.feasible(1.0));
    EXPECT_TRUE(r.clause_failure.empty());
    EXPECT_EQ(r.worst_clause, -1);
    const InfeasibleInitialState error(2, r, 0.05);
    EXPECT_STREQ(error.what(), "initial state distribution 2: risk unknown (its mean or covariance is not finite)");
    EXPECT_EQ(error.distribution(), 2u);
  }
}

TEST(InitialRisk, NoSafeSetNoRisk) {
  const InitialRisk r = initial_risk(SafeRegion{}, {Eigen::VectorXd::Zero(2), Eigen::Matrix2d::Identity()});
  EXPECT_EQ(r.risk, 0.0);
  EXPECT_TRUE(r.feasible(0.01));
  EXPECT_EQ(r.worst_clause, -1);
  const InfeasibleInitialState error(
      0,
      initial_risk(make_safe_region(make_set({{literal(0, Relation::kAtLeast, 1.0f, 0)}}), 2),
                   {Eigen::VectorXd::Zero(2), Eigen::Matrix2d::Identity()}),
      0.05);
  EXPECT_NE(std::string(error.what()).find("clause 0 literal 0 fails with probability 0.84"), std::string::npos)
      << error.what();
}

}  // namespace
}  // namespace safepilco::learn
