#include "safepilco/learn/gaussian.h"

#include <gtest/gtest.h>

#include <cmath>

namespace safepilco::learn {
namespace {

// P(X <= h, Y <= k) by composite Simpson on phi(x) Phi((k - rho x)/sqrt(1 - rho^2)), x in [-10, h].
double bvn_by_quadrature(double h, double k, double rho) {
  const int n = 20000;
  const double lo = -10.0, step = (h - lo) / n, s = std::sqrt(1.0 - rho * rho);
  auto f = [&](double x) { return normal_pdf(x) * normal_cdf((k - rho * x) / s); };
  double sum = f(lo) + f(h);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(lo + i * step);
  return sum * step / 3.0;
}

TEST(Gaussian, NormalCdfKnownValues) {
  EXPECT_DOUBLE_EQ(normal_cdf(0.0), 0.5);
  EXPECT_NEAR(normal_cdf(1.959963984540054), 0.975, 1e-15);
  EXPECT_NEAR(normal_cdf(-3.0), 0.0013498980316300946, 1e-17);
  EXPECT_EQ(normal_cdf(kInf), 1.0);
  EXPECT_EQ(normal_cdf(-kInf), 0.0);
}

TEST(Gaussian, QuantileInvertsCdf) {
  for (double p : {1e-300, 1e-12, 1e-5, 0.01, 0.02425, 0.2, 0.5, 0.7, 0.975, 1 - 1e-9}) {
    const double x = normal_quantile(p);
    EXPECT_NEAR(normal_cdf(x) / p, 1.0, 1e-13) << p;
  }
  EXPECT_EQ(normal_quantile(0.0), -kInf);
  EXPECT_EQ(normal_quantile(1.0), kInf);
  EXPECT_TRUE(std::isnan(normal_quantile(1.5)));
}

TEST(Gaussian, BivariateMatchesQuadratureAcrossAllBranches) {
  for (double rho : {-0.99, -0.95, -0.8, -0.5, -0.2, 0.0, 0.1, 0.4, 0.7, 0.9, 0.93, 0.999}) {
    for (double h : {-2.5, -0.3, 0.0, 1.1, 3.0}) {
      for (double k : {-1.7, 0.2, 2.4}) {
        EXPECT_NEAR(bivariate_normal_cdf(h, k, rho).value, bvn_by_quadrature(h, k, rho), 2e-12)
            << h << " " << k << " " << rho;
      }
    }
  }
}

TEST(Gaussian, BivariateLimits) {
  EXPECT_NEAR(bivariate_normal_cdf(0.3, -0.4, 0.0).value, normal_cdf(0.3) * normal_cdf(-0.4), 1e-16);
  EXPECT_NEAR(bivariate_normal_cdf(0.3, -0.4, 1.0).value, normal_cdf(-0.4), 1e-15);
  EXPECT_NEAR(bivariate_normal_cdf(0.3, -0.4, -1.0).value, 0.0, 1e-15);
  EXPECT_NEAR(bivariate_normal_cdf(0.8, 0.1, -1.0).value, normal_cdf(0.8) - normal_cdf(-0.1), 1e-15);
  EXPECT_EQ(bivariate_normal_cdf(-kInf, 0.4, 0.3).value, 0.0);
  EXPECT_NEAR(bivariate_normal_cdf(kInf, 0.4, 0.3).value, normal_cdf(0.4), 1e-16);
  EXPECT_EQ(bivariate_normal_cdf(kInf, kInf, 0.3).value, 1.0);
}

TEST(Gaussian, BivariateDerivativesMatchFiniteDifferences) {
  const double eps = 1e-6;
  for (double rho : {-0.97, -0.6, 0.05, 0.5, 0.95}) {
    for (auto [h, k] : {std::pair{-0.7, 0.4}, std::pair{1.3, 1.9}, std::pair{0.0, -2.0}}) {
      const BivariateCdf f = bivariate_normal_cdf(h, k, rho);
      auto v = [](double a, double b, double r) { return bivariate_normal_cdf(a, b, r).value; };
      EXPECT_NEAR(f.d_h, (v(h + eps, k, rho) - v(h - eps, k, rho)) / (2 * eps), 1e-8);
      EXPECT_NEAR(f.d_k, (v(h, k + eps, rho) - v(h, k - eps, rho)) / (2 * eps), 1e-8);
      EXPECT_NEAR(f.d_rho, (v(h, k, rho + eps) - v(h, k, rho - eps)) / (2 * eps), 1e-8);
    }
  }
}

}  // namespace
}  // namespace safepilco::learn
