#include "mvn_qmc.h"

#include <unsupported/Eigen/AutoDiff>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "safepilco/config.h"
#include "safepilco/envs/random.h"
#include "safepilco/learn/gaussian.h"

namespace safepilco::learn::detail {
namespace {

// Derivative directions: k means plus k(k+1)/2 covariance entries; fixed capacity, no heap.
constexpr int kMaxDirections = static_cast<int>(kMaxStateDim + kMaxStateDim * (kMaxStateDim + 1) / 2);
using Derivatives = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDirections, 1>;
using Dual = Eigen::AutoDiffScalar<Derivatives>;

Dual cdf(const Dual& x) { return Dual(normal_cdf(x.value()), x.derivatives() * normal_pdf(x.value())); }

Dual quantile(const Dual& p) {
  const double y = normal_quantile(p.value());
  return Dual(y, p.derivatives() / normal_pdf(y));
}

// The first primes' square roots generate the rank-1 lattice (Richtmyer).
constexpr double kLatticeGenerators[] = {1.4142135623730951, 1.7320508075688772, 2.2360679774997896,
                                         2.6457513110645907, 3.3166247903554,    3.605551275463989,
                                         4.123105625617661,  4.358898943540674,  4.795831523312719};
static_assert(sizeof(kLatticeGenerators) / sizeof(double) + 1 >= kMaxStateDim, "lattice too small");

}  // namespace

MvnBox mvn_box_qmc(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, const Eigen::VectorXd& mean,
                   const Eigen::MatrixXd& cov, bool with_gradient, const QmcOptions& options) {
  const int k = static_cast<int>(mean.size());
  const int directions = with_gradient ? k + k * (k + 1) / 2 : 0;

  // Integrate the most constrained dimensions first (Genz's prioritisation); the order is fixed
  // by the current values, the estimate is smooth in (m, S) between order changes.
  std::vector<int> order(static_cast<std::size_t>(k));
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> marginal(static_cast<std::size_t>(k));
  for (int i = 0; i < k; ++i) {
    const double s = std::sqrt(cov(i, i));
    marginal[static_cast<std::size_t>(i)] = normal_cdf((hi(i) - mean(i)) / s) - normal_cdf((lo(i) - mean(i)) / s);
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return marginal[static_cast<std::size_t>(a)] < marginal[static_cast<std::size_t>(b)];
  });

  // Seed the dual numbers: direction index of m_i and of S_ij (i >= j), in original indices.
  auto cov_direction = [k](int i, int j) {
    if (i < j) std::swap(i, j);
    return k + i * (i + 1) / 2 + j;
  };
  Eigen::Matrix<Dual, Eigen::Dynamic, Eigen::Dynamic> L(k, k);
  std::vector<Dual> a(static_cast<std::size_t>(k)), b(static_cast<std::size_t>(k));
  std::vector<bool> a_finite(static_cast<std::size_t>(k)), b_finite(static_cast<std::size_t>(k));
  for (int r = 0; r < k; ++r) {
    const int i = order[static_cast<std::size_t>(r)];
    Derivatives dm = Derivatives::Zero(directions);
    if (with_gradient) dm(i) = -1.0;  // bounds are centred: lo - m
    a[static_cast<std::size_t>(r)] = Dual(lo(i) - mean(i), dm);
    b[static_cast<std::size_t>(r)] = Dual(hi(i) - mean(i), dm);
    a_finite[static_cast<std::size_t>(r)] = std::isfinite(lo(i));
    b_finite[static_cast<std::size_t>(r)] = std::isfinite(hi(i));
    for (int c = 0; c < k; ++c) {
      const int j = order[static_cast<std::size_t>(c)];
      Derivatives ds = Derivatives::Zero(directions);
      if (with_gradient) ds(cov_direction(i, j)) = 1.0;
      L(r, c) = Dual(cov(i, j), ds);
    }
  }
  // Cholesky in dual numbers (the permuted covariance is positive definite by contract).
  for (int c = 0; c < k; ++c) {
    Dual diag = L(c, c);
    for (int p = 0; p < c; ++p) diag -= L(c, p) * L(c, p);
    if (!(diag.value() > 0.0)) diag = Dual(kMinRiskVariance, Derivatives::Zero(directions));
    L(c, c) = sqrt(diag);
    for (int r = c + 1; r < k; ++r) {
      Dual v = L(r, c);
      for (int p = 0; p < c; ++p) v -= L(r, p) * L(c, p);
      L(r, c) = v / L(c, c);
    }
  }

  // The shifts from envs::Rng: the std:: distributions are not specified bit for bit, and
  // the estimate should be the same number with every standard library.
  envs::Rng rng(options.seed);
  const Dual zero(0.0, Derivatives::Zero(directions));
  const Dual one(1.0, Derivatives::Zero(directions));
  double sum_of_means = 0.0, sum_of_squares = 0.0;
  Derivatives derivative_sum = Derivatives::Zero(directions);
  std::vector<Dual> y(static_cast<std::size_t>(k));
  for (int shift = 0; shift < options.shifts; ++shift) {
    double shift_offset[kMaxStateDim] = {};
    for (int j = 0; j + 1 < k; ++j) shift_offset[j] = rng.uniform();
    Dual shift_sum = zero;
    for (int n = 1; n <= options.points_per_shift; ++n) {
      Dual f = one;
      for (int r = 0; r < k; ++r) {
        Dual t = zero;
        for (int c = 0; c < r; ++c) t += L(r, c) * y[static_cast<std::size_t>(c)];
        const std::size_t ur = static_cast<std::size_t>(r);
        // The conditional bounds alpha = (a - t) / L_rr, beta = (b - t) / L_rr. An interval above
        // the mode (alpha + beta > 0) is reflected, x -> -x with w -> 1 - w: the same factor and
        // the same point mathematically, computed from the small tail masses Phi(-beta),
        // Phi(-alpha) instead of Phi(alpha), Phi(beta) near 1, whose difference cancels to a few
        // ulps and whose point rounds to 1 (Phi^-1 = inf, then inf * 0 = NaN in the derivatives).
        const bool reflect = a_finite[ur] && (!b_finite[ur] || a[ur].value() + b[ur].value() > 2.0 * t.value());
        Dual lower = zero, upper = one;
        if (reflect) {
          if (b_finite[ur]) lower = cdf((t - b[ur]) / L(r, r));
          upper = cdf((t - a[ur]) / L(r, r));
        } else {
          if (a_finite[ur]) lower = cdf((a[ur] - t) / L(r, r));
          if (b_finite[ur]) upper = cdf((b[ur] - t) / L(r, r));
        }
        const Dual mass = upper - lower;
        f *= mass;
        if (r + 1 == k) break;
        // Below the smallest normal double the factor is 0 to working precision, and its point
        // is not representable (Phi^-1 of an underflowed mass is -inf): the point counts 0.
        if (!(mass.value() >= std::numeric_limits<double>::min())) {
          f = zero;
          break;
        }
        // Periodised (tent-transformed) lattice coordinate in (0, 1).
        const double frac = std::fmod(n * kLatticeGenerators[r] + shift_offset[r], 1.0);
        const double w = std::clamp(std::abs(2.0 * frac - 1.0), 1e-12, 1.0 - 1e-12);
        y[ur] = reflect ? -quantile(lower + (1.0 - w) * mass) : quantile(lower + w * mass);
      }
      shift_sum += f;
    }
    const double shift_mean = shift_sum.value() / options.points_per_shift;
    sum_of_means += shift_mean;
    sum_of_squares += shift_mean * shift_mean;
    if (with_gradient) derivative_sum += shift_sum.derivatives() / options.points_per_shift;
  }
  MvnBox out;
  const double m = options.shifts;
  out.value = sum_of_means / m;
  out.error =
      options.shifts > 1 ? std::sqrt(std::max(0.0, (sum_of_squares / m - out.value * out.value) / (m - 1.0))) : 0.0;
  if (with_gradient) {
    derivative_sum /= m;
    out.d_mean = derivative_sum.head(k);
    out.d_cov.resize(k, k);
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) out.d_cov(i, j) = (i == j ? 1.0 : 0.5) * derivative_sum(cov_direction(i, j));
  }
  return out;
}

}  // namespace safepilco::learn::detail
