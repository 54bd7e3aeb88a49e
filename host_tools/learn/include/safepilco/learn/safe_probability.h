// Gaussian mass of a safe set: q = P(x in safe set) for x ~ N(m, S), with its analytic gradient.
//
// The safe set is the shared constraint language of lib/ (safepilco/safe_set.h): a conjunction
// of clauses, each a disjunction of per-dimension interval literals. By De Morgan and
// inclusion–exclusion over the clauses,
//   q = sum over subsets C of the clauses of (-1)^|C| P(AND_{c in C} AND_{l in c} NOT l),
// and each term is the probability of a union of disjoint axis-aligned boxes in the joint
// Gaussian of the dimensions it involves (correlations included):
//   1 dimension: the normal CDF; 2 dimensions: the bivariate normal CDF (Drezner–Wesolowsky/
//   Genz), both exact to ~1e-15; 3 or more: Genz's separation-of-variables integral estimated by
//   randomised rank-1 lattice quasi-Monte-Carlo with a fixed seed, so that the estimate (and its
//   exact derivative, by forward-mode differentiation) is a deterministic smooth function of
//   (m, S). The standard error over the random shifts is reported in `error`.
// Standard deviations sqrt(S_dd) are the Normal scales (the Python reference used variances).
#ifndef SAFEPILCO_LEARN_SAFE_PROBABILITY_H_
#define SAFEPILCO_LEARN_SAFE_PROBABILITY_H_

#include <Eigen/Dense>
#include <vector>

#include "safepilco/safe_set.h"

namespace safepilco::learn {

// A closed interval [lo, hi] of the real line; lo may be -inf and hi +inf.
struct Interval {
  double lo;
  double hi;
};

// One literal in double precision: the set of values of x_dim where it holds, as disjoint
// sorted intervals (an Outside literal holds on two half-lines).
struct IntervalLiteral {
  int dim = 0;
  std::vector<Interval> holds;
};

// A safe set in double precision and in the coordinates the model predicts in.
struct SafeRegion {
  std::vector<std::vector<IntervalLiteral>> clauses;  // AND of ORs; no clauses = everything
  bool empty() const { return clauses.empty(); }
};

// Converts the device constraint language into the trainer's, mapping raw bounds b to
// normalised ones (b - mean_d) / std_d. Pass empty vectors for no normalisation. Throws
// std::invalid_argument naming the clause and literal for bad dims, non-finite or unordered
// bounds, or a non-positive std.
SafeRegion make_safe_region(const SafeSet& set, int state_dim, const Eigen::VectorXd& mean = {},
                            const Eigen::VectorXd& std = {});

// Whether a concrete state is in the set (double-precision twin of the gate's check).
bool contains(const SafeRegion& region, const Eigen::VectorXd& x);

struct QmcOptions {
  int points_per_shift = 256;  // lattice size
  int shifts = 8;              // random shifts (error estimate)
  unsigned long long seed = 0x5AFE5AFEull;
};

struct SafeMass {
  double value = 1.0;      // q
  Eigen::VectorXd d_mean;  // dq/dm (D)
  Eigen::MatrixXd d_cov;   // dq/dS (D x D, symmetric: dq = sum_ij d_cov_ij dS_ij for symmetric dS)
  double error = 0.0;      // standard error of the quasi-Monte-Carlo part (0 when exact)
};

// Variances below this floor are raised to it (a deterministic state has a point mass; the
// floor keeps the CDFs and their derivatives finite).
inline constexpr double kMinRiskVariance = 1e-12;

SafeMass safe_mass(const SafeRegion& region, const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov,
                   bool with_gradient = true, const QmcOptions& qmc = {});

// Probability of the box {lo_i <= x_dims[i] <= hi_i} under N(mean, cov), with gradient scattered
// into the full D-dimensional d_mean/d_cov (added to what they hold, times `weight`).
double box_probability(const std::vector<int>& dims, const std::vector<Interval>& box, const Eigen::VectorXd& mean,
                       const Eigen::MatrixXd& cov, double weight, Eigen::VectorXd* d_mean, Eigen::MatrixXd* d_cov,
                       double* error, const QmcOptions& qmc);

}  // namespace safepilco::learn

#endif  // SAFEPILCO_LEARN_SAFE_PROBABILITY_H_
