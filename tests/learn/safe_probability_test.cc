#include "safepilco/learn/safe_probability.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "safepilco/envs/random.h"
#include "safepilco/learn/gaussian.h"
#include "trainer_support.h"

namespace safepilco::learn {
namespace {

using testing::literal;
using testing::make_set;

// The tests' random inputs come from seeded envs::Rng streams (its own distributions, the same
// draws with every standard library), never from std::rand (Eigen's Random): with a global
// generator a test's inputs would depend on which tests ran before it in the process.
Eigen::MatrixXd random_covariance(int d, envs::Rng& rng, double scale) {
  Eigen::MatrixXd a(d, d);
  for (int i = 0; i < a.size(); ++i) a.data()[i] = rng.normal();
  return scale * (a * a.transpose() / d + 0.2 * Eigen::MatrixXd::Identity(d, d));
}

double monte_carlo(const SafeRegion& region, const Eigen::VectorXd& m, const Eigen::MatrixXd& s, int samples) {
  envs::Rng rng(12345);
  const Eigen::MatrixXd l = s.llt().matrixL();
  int inside = 0;
  Eigen::VectorXd z(m.size());
  for (int i = 0; i < samples; ++i) {
    for (Eigen::Index j = 0; j < z.size(); ++j) z(j) = rng.normal();
    inside += contains(region, m + l * z);
  }
  return static_cast<double>(inside) / samples;
}

// Central differences with symmetric covariance perturbations: compares sum_ij G_ij dS_ij.
void expect_gradient_matches(const SafeRegion& region, const Eigen::VectorXd& m, const Eigen::MatrixXd& s, double tol) {
  const SafeMass q = safe_mass(region, m, s);
  const double eps = 1e-6;
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    Eigen::VectorXd mp = m, mm = m;
    mp(i) += eps;
    mm(i) -= eps;
    const double fd = (safe_mass(region, mp, s).value - safe_mass(region, mm, s).value) / (2 * eps);
    EXPECT_NEAR(q.d_mean(i), fd, tol) << "d/dm " << i;
    for (Eigen::Index j = 0; j <= i; ++j) {
      Eigen::MatrixXd sp = s, sm = s;
      sp(i, j) += eps;
      sm(i, j) -= eps;
      if (i != j) {
        sp(j, i) += eps;
        sm(j, i) -= eps;
      }
      const double fds = (safe_mass(region, m, sp).value - safe_mass(region, m, sm).value) / (2 * eps);
      const double analytic = i == j ? q.d_cov(i, i) : q.d_cov(i, j) + q.d_cov(j, i);
      EXPECT_NEAR(analytic, fds, tol) << "d/dS " << i << "," << j;
    }
  }
  EXPECT_TRUE(q.d_cov.isApprox(q.d_cov.transpose()));
}

TEST(SafeProbability, SingleIntervalIsExact) {
  const SafeRegion r = make_safe_region(make_set({{literal(1, Relation::kInside, -1.0f, 2.0f)}}), 3);
  Eigen::VectorXd m(3);
  m << 0.0, 0.5, 0.0;
  Eigen::MatrixXd s = Eigen::MatrixXd::Identity(3, 3);
  s(1, 1) = 4.0;  // std 2: the reference would have used 4
  const double expected = normal_cdf((2.0 - 0.5) / 2.0) - normal_cdf((-1.0 - 0.5) / 2.0);
  EXPECT_NEAR(safe_mass(r, m, s).value, expected, 1e-15);
}

TEST(SafeProbability, HalfLinesAndOutside) {
  Eigen::VectorXd m(1);
  m << 0.3;
  Eigen::MatrixXd s(1, 1);
  s << 0.25;
  const auto q = [&](Literal l) { return safe_mass(make_safe_region(make_set({{l}}), 1), m, s).value; };
  EXPECT_NEAR(q(literal(0, Relation::kAtMost, 0, 1.0f)), normal_cdf((1.0 - 0.3) / 0.5), 1e-15);
  EXPECT_NEAR(q(literal(0, Relation::kAtLeast, 1.0f, 0)), 1.0 - normal_cdf((1.0 - 0.3) / 0.5), 1e-15);
  EXPECT_NEAR(q(literal(0, Relation::kOutside, -0.5f, 0.5f)),
              1.0 - normal_cdf((0.5 - 0.3) / 0.5) + normal_cdf((-0.5 - 0.3) / 0.5), 1e-15);
}

TEST(SafeProbability, EmptySetIsEverything) {
  const SafeRegion r = make_safe_region(SafeSet{}, 2);
  const SafeMass q = safe_mass(r, Eigen::VectorXd::Zero(2), Eigen::MatrixXd::Identity(2, 2));
  EXPECT_EQ(q.value, 1.0);
  EXPECT_TRUE(q.d_mean.isZero());
}

// The paper's junction: |x1| > 1 OR |x3| > 1, with correlated positions.
TEST(SafeProbability, CarsDisjunctionMatchesMonteCarlo) {
  const SafeRegion r = make_safe_region(
      make_set({{literal(0, Relation::kOutside, -1.0f, 1.0f), literal(2, Relation::kOutside, -1.0f, 1.0f)}}), 4);
  envs::Rng rng(7);
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::VectorXd m = 0.8 * rng.uniform_vector(-Eigen::VectorXd::Ones(4), Eigen::VectorXd::Ones(4));
    const Eigen::MatrixXd s = random_covariance(4, rng, 0.6);
    const double q = safe_mass(r, m, s).value;
    const int n = 400000;
    const double mc = monte_carlo(r, m, s, n);
    EXPECT_NEAR(q, mc, 4.0 * std::sqrt(mc * (1 - mc) / n) + 1e-4) << trial;
    expect_gradient_matches(r, m, s, 1e-7);
  }
}

// Three conjoined intervals of a 4-D state: Genz's quasi-Monte-Carlo path.
SafeRegion three_intervals() {
  return make_safe_region(make_set({{literal(0, Relation::kInside, -1.0f, 1.5f)},
                                    {literal(1, Relation::kInside, -0.5f, 2.0f)},
                                    {literal(3, Relation::kAtMost, 0, 0.7f)}}),
                          4);
}

TEST(SafeProbability, ThreeDimensionalBoxMatchesMonteCarlo) {
  const SafeRegion r = three_intervals();
  envs::Rng rng(3);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd m = 0.5 * rng.uniform_vector(-Eigen::VectorXd::Ones(4), Eigen::VectorXd::Ones(4));
    const Eigen::MatrixXd s = random_covariance(4, rng, 0.8);
    const SafeMass q = safe_mass(r, m, s);
    EXPECT_LT(q.error, 2e-3);
    const int n = 400000;
    const double mc = monte_carlo(r, m, s, n);
    EXPECT_NEAR(q.value, mc, 4.0 * std::sqrt(mc * (1 - mc) / n) + 4.0 * q.error) << trial;
    // The estimate is a smooth deterministic function: its derivative is exact for it.
    expect_gradient_matches(r, m, s, 1e-6);
  }
}

// The input that gave NaN derivatives (formerly drawn by the 3-D test after the cars test): at
// some lattice points the second conditional interval lies ~8.4 standard deviations above its
// mean, Phi(alpha) = 1 - 1e-16, Phi(beta) = 1, and the point Phi^-1(Phi(alpha) + w (Phi(beta) -
// Phi(alpha))) rounded to Phi^-1(1) = inf; its derivative and the next row's were inf * 0.
TEST(SafeProbability, UpperTailConditionalIntervalHasFiniteGradient) {
  const SafeRegion r = three_intervals();
  Eigen::VectorXd m(4);
  m << -0.34332091074591542, -0.0990556057538165, -0.37020955321854426, -0.39119119797423074;
  Eigen::MatrixXd s(4, 4);
  s << 0.73890358156041958, -0.59233131589915766, -0.082210113178980929, 0.11005448823065973,  //
      -0.59233131589915766, 0.86682578582078895, 0.076566139414288595, -0.10576363995857008,   //
      -0.082210113178980929, 0.076566139414288595, 0.67587933777497045, 0.35894364083100638,   //
      0.11005448823065973, -0.10576363995857008, 0.35894364083100638, 0.76912572385217237;
  const SafeMass q = safe_mass(r, m, s);
  ASSERT_TRUE(std::isfinite(q.value));
  EXPECT_NEAR(q.value, 0.402958, 2e-6);
  EXPECT_TRUE(q.d_mean.allFinite()) << q.d_mean.transpose();
  EXPECT_TRUE(q.d_cov.allFinite()) << q.d_cov;
  expect_gradient_matches(r, m, s, 1e-6);
}

// Independent coordinates make every conditional factor a constant: the estimate is the exact
// product of 1-D masses, to relative round-off even 8-9 standard deviations up, where
// Phi(9) - Phi(8) as a difference of numbers near 1 has no correct digit.
TEST(SafeProbability, UpperTailBoxOfIndependentCoordinatesIsExact) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const std::vector<int> dims{0, 1, 2};
  const std::vector<Interval> box{{8.0, 9.0}, {8.5, kInf}, {-kInf, 0.3}};
  const Eigen::VectorXd m = Eigen::VectorXd::Zero(3);
  const Eigen::MatrixXd s = Eigen::MatrixXd::Identity(3, 3);
  Eigen::VectorXd d_mean = Eigen::VectorXd::Zero(3);
  Eigen::MatrixXd d_cov = Eigen::MatrixXd::Zero(3, 3);
  double error = 0.0;
  const double p = box_probability(dims, box, m, s, 1.0, &d_mean, &d_cov, &error, QmcOptions{});
  const double f0 = normal_cdf(-8.0) - normal_cdf(-9.0), f1 = normal_cdf(-8.5), f2 = normal_cdf(0.3);
  const Eigen::Vector3d expected_d_mean((normal_pdf(8.0) - normal_pdf(9.0)) * f1 * f2, normal_pdf(8.5) * f0 * f2,
                                        -normal_pdf(0.3) * f0 * f1);
  EXPECT_NEAR(p, f0 * f1 * f2, 1e-12 * f0 * f1 * f2);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(d_mean(i), expected_d_mean(i), 1e-12 * std::abs(expected_d_mean(i))) << i;
  EXPECT_NEAR(error, 0.0, 1e-12 * p);
}

// A seeded sweep of the quasi-Monte-Carlo path (3 to 5 dimensions): well-conditioned and
// near-degenerate covariances (correlations near +-1, rank deficient, variances at the floor,
// scales 1e-6..1e2), bounds half-infinite, narrow, or 5 to 40 standard deviations out in either
// tail. Every value must be a probability and every derivative finite; with and without the
// gradient the value is the same number.
TEST(SafeProbability, QuasiMonteCarloIsFiniteOnRandomBoxes) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  envs::Rng rng(20240611);
  const QmcOptions qmc;  // the lattice the trainer uses
  for (int trial = 0; trial < 300; ++trial) {
    const int k = 3 + trial % 3;
    Eigen::MatrixXd s;
    switch ((trial / 3) % 6) {
      case 0:  // well conditioned, log-uniform scale
        s = random_covariance(k, rng, std::pow(10.0, rng.uniform(-6.0, 2.0)));
        break;
      case 1: {  // nearly rank one: correlations within 1e-9 of +-1
        const Eigen::VectorXd v = rng.normal_vector(k);
        s = v * v.transpose() + 1e-9 * Eigen::MatrixXd::Identity(k, k);
        break;
      }
      case 2: {  // exactly rank two (singular; the Cholesky pivots reach 0 or round-off)
        const Eigen::VectorXd u = rng.normal_vector(k), v = rng.normal_vector(k);
        s = u * u.transpose() + v * v.transpose();
        break;
      }
      case 3: {  // variances at the floor on some dimensions
        s = random_covariance(k, rng, 1.0);
        for (int i = 0; i < k; ++i) {
          if (rng.uniform() < 0.5) continue;
          s.row(i).setZero();
          s.col(i).setZero();
          s(i, i) = kMinRiskVariance;
        }
        break;
      }
      case 4: {  // equicorrelated, rho = +-(1 - 1e-7) (the negative one is kept positive definite)
        const double rho = rng.uniform() < 0.5 ? 1.0 - 1e-7 : -1.0 / (k - 1) + 1e-7;
        s = (1.0 - rho) * Eigen::MatrixXd::Identity(k, k) + rho * Eigen::MatrixXd::Ones(k, k);
        break;
      }
      default:  // strongly correlated, unit-ish scale
        s = random_covariance(k, rng, 1.0) * 0.01 + 0.99 * Eigen::MatrixXd::Ones(k, k);
        break;
    }
    const Eigen::VectorXd m = rng.normal_vector(k);
    std::vector<int> dims(static_cast<std::size_t>(k));
    std::vector<Interval> box(static_cast<std::size_t>(k));
    for (int i = 0; i < k; ++i) {
      dims[static_cast<std::size_t>(i)] = i;
      const double sd = std::sqrt(std::max(s(i, i), kMinRiskVariance));
      const double tail = rng.uniform(5.0, 40.0) * sd * (rng.uniform() < 0.5 ? -1.0 : 1.0);
      Interval& b = box[static_cast<std::size_t>(i)];
      switch (static_cast<int>(rng.uniform() * 7.0)) {
        case 0: b = {-kInf, m(i) + tail}; break;                    // half-line, ends in a tail
        case 1: b = {m(i) + tail, kInf}; break;                     // half-line from a tail
        case 2: b = {m(i) + tail, m(i) + tail + 2.0 * sd}; break;   // an interval in a tail
        case 3: b = {m(i) + tail, m(i) + tail + 1e-3 * sd}; break;  // a narrow one in a tail
        case 4: b = {m(i) - 1e-3 * sd, m(i) + 1e-3 * sd}; break;    // narrow, at the mean
        case 5: b = {-kInf, kInf}; break;                           // unconstrained
        default: {
          const double lo = m(i) + rng.uniform(-3.0, 3.0) * sd;
          b = {lo, lo + rng.uniform(0.0, 3.0) * sd};
          break;
        }
      }
    }
    Eigen::VectorXd d_mean = Eigen::VectorXd::Zero(k);
    Eigen::MatrixXd d_cov = Eigen::MatrixXd::Zero(k, k);
    double error = 0.0, error_no_gradient = 0.0;
    const double p = box_probability(dims, box, m, s, 1.0, &d_mean, &d_cov, &error, qmc);
    const double p_no_gradient = box_probability(dims, box, m, s, 1.0, nullptr, nullptr, &error_no_gradient, qmc);
    const std::string where = "trial " + std::to_string(trial);
    EXPECT_TRUE(p >= 0.0 && p <= 1.0) << where << ": " << p;
    EXPECT_EQ(p, p_no_gradient) << where;
    EXPECT_TRUE(std::isfinite(error)) << where;
    EXPECT_TRUE(d_mean.allFinite()) << where << ": " << d_mean.transpose();
    EXPECT_TRUE(d_cov.allFinite()) << where << ":\n" << d_cov;
  }
}

// Several clauses with several literals: inclusion-exclusion over clauses, repeated dims.
TEST(SafeProbability, MixedClausesMatchMonteCarlo) {
  const SafeRegion r =
      make_safe_region(make_set({{literal(0, Relation::kOutside, -1.0f, 0.5f), literal(1, Relation::kAtLeast, 0.2f, 0)},
                                 {literal(0, Relation::kAtMost, 0, 2.0f), literal(2, Relation::kInside, -1.0f, 1.0f)}}),
                       3);
  envs::Rng rng(11);
  Eigen::VectorXd m(3);
  m << 0.2, -0.1, 0.4;
  const Eigen::MatrixXd s = random_covariance(3, rng, 1.0);
  const double q = safe_mass(r, m, s).value;
  const int n = 400000;
  const double mc = monte_carlo(r, m, s, n);
  EXPECT_NEAR(q, mc, 4.0 * std::sqrt(mc * (1 - mc) / n) + 2e-3);
}

TEST(SafeProbability, NormalisationMapsBounds) {
  const SafeSet set = make_set({{literal(0, Relation::kInside, 1.0f, 3.0f)}});
  Eigen::VectorXd mean(1), sd(1);
  mean << 2.0;
  sd << 0.5;
  const SafeRegion r = make_safe_region(set, 1, mean, sd);
  ASSERT_EQ(r.clauses[0][0].holds.size(), 1u);
  EXPECT_DOUBLE_EQ(r.clauses[0][0].holds[0].lo, -2.0);
  EXPECT_DOUBLE_EQ(r.clauses[0][0].holds[0].hi, 2.0);
}

TEST(SafeProbability, RejectsBadSets) {
  EXPECT_THROW(make_safe_region(make_set({{literal(5, Relation::kInside, 0.0f, 1.0f)}}), 4), std::invalid_argument);
  EXPECT_THROW(make_safe_region(make_set({{literal(0, Relation::kInside, 1.0f, 0.0f)}}), 4), std::invalid_argument);
  EXPECT_THROW(make_safe_region(make_set({{literal(0, Relation::kInside, NAN, 0.0f)}}), 4), std::invalid_argument);
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(4), sd = Eigen::VectorXd::Zero(4);
  EXPECT_THROW(make_safe_region(make_set({{literal(0, Relation::kInside, 0.0f, 1.0f)}}), 4, mean, sd),
               std::invalid_argument);
}

TEST(SafeProbability, DeterministicStateGivesIndicator) {
  const SafeRegion r = make_safe_region(make_set({{literal(0, Relation::kAtMost, 0, 1.0f)}}), 1);
  Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(1, 1);
  EXPECT_NEAR(safe_mass(r, Eigen::VectorXd::Constant(1, 0.5), zero).value, 1.0, 1e-15);
  EXPECT_NEAR(safe_mass(r, Eigen::VectorXd::Constant(1, 1.5), zero).value, 0.0, 1e-15);
}

}  // namespace
}  // namespace safepilco::learn
