// Univariate and bivariate normal distribution functions used by the risk computation.
#ifndef SAFEPILCO_LEARN_GAUSSIAN_H_
#define SAFEPILCO_LEARN_GAUSSIAN_H_

namespace safepilco::learn {

inline constexpr double kInf = __builtin_huge_val();

// Standard normal density and CDF; the CDF accepts +-infinity.
double normal_pdf(double x);
double normal_cdf(double x);
// Inverse of normal_cdf on (0, 1): Acklam's rational approximation refined by one Halley step
// (full double precision).
double normal_quantile(double p);

// Standard bivariate normal CDF P(X <= h, Y <= k) for correlation rho in [-1, 1], with its
// partial derivatives. Genz's implementation of the Drezner–Wesolowsky method (Gauss–Legendre
// quadrature of Plackett's identity, 6/12/20 nodes by |rho|), absolute accuracy ~1e-15.
// h and k may be +-infinity.
struct BivariateCdf {
  double value = 0.0;
  double d_h = 0.0;  // phi(h) Phi((k - rho h) / sqrt(1 - rho^2))
  double d_k = 0.0;
  double d_rho = 0.0;  // the bivariate density at (h, k)
};
BivariateCdf bivariate_normal_cdf(double h, double k, double rho);

}  // namespace safepilco::learn

#endif  // SAFEPILCO_LEARN_GAUSSIAN_H_
