#include "safepilco/learn/gaussian.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace safepilco::learn {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;
constexpr double kInvSqrt2 = 0.70710678118654752440084436210485;

// Gauss–Legendre nodes (one half, the rule is symmetric) and weights on [-1, 1].
struct LegendreRule {
  int size;
  std::array<double, 10> x;
  std::array<double, 10> w;
};
constexpr LegendreRule kRule6{3,
                              {0.9324695142031522, 0.6612093864662647, 0.2386191860831970},
                              {0.1713244923791705, 0.3607615730481384, 0.4679139345726904}};
constexpr LegendreRule kRule12{6,
                               {0.9815606342467191, 0.9041172563704750, 0.7699026741943050, 0.5873179542866171,
                                0.3678314989981802, 0.1252334085114692},
                               {0.04717533638651177, 0.1069393259953183, 0.1600783285433464, 0.2031674267230659,
                                0.2334925365383547, 0.2491470458134029}};
constexpr LegendreRule kRule20{
    10,
    {0.9931285991850949, 0.9639719272779138, 0.9122344282513259, 0.8391169718222188, 0.7463319064601508,
     0.6360536807265150, 0.5108670019508271, 0.3737060887154196, 0.2277858511416451, 0.07652652113349733},
    {0.01761400713915212, 0.04060142980038694, 0.06267204833410906, 0.08327674157670475, 0.1019301198172404,
     0.1181945319615184, 0.1316886384491766, 0.1420961093183821, 0.1491729864726037, 0.1527533871307259}};

// Upper orthant probability P(X > h, Y > k), Genz's BVNU (finite h, k, |r| < 1 or |r| = 1).
double bivariate_upper(double h, double k, double r) {
  const double abs_r = std::abs(r);
  const LegendreRule& rule = abs_r < 0.3 ? kRule6 : (abs_r < 0.75 ? kRule12 : kRule20);
  double hk = h * k;
  double bvn = 0.0;
  if (abs_r < 0.925) {
    const double hs = (h * h + k * k) / 2.0;
    const double asr = std::asin(r);
    for (int i = 0; i < rule.size; ++i) {
      for (const double sign : {-1.0, 1.0}) {
        const double sn = std::sin(asr * (sign * rule.x[i] + 1.0) / 2.0);
        bvn += rule.w[i] * std::exp((sn * hk - hs) / (1.0 - sn * sn));
      }
    }
    return bvn * asr / (2.0 * kTwoPi) + normal_cdf(-h) * normal_cdf(-k);
  }
  if (r < 0.0) {
    k = -k;
    hk = -hk;
  }
  if (abs_r < 1.0) {
    const double as = (1.0 - r) * (1.0 + r);
    double a = std::sqrt(as);
    const double bs = (h - k) * (h - k);
    const double c = (4.0 - hk) / 8.0;
    const double d = (12.0 - hk) / 16.0;
    bvn = a * std::exp(-(bs / as + hk) / 2.0) *
          (1.0 - c * (bs - as) * (1.0 - d * bs / 5.0) / 3.0 + c * d * as * as / 5.0);
    if (hk > -160.0) {
      const double b = std::sqrt(bs);
      bvn -= std::exp(-hk / 2.0) * std::sqrt(kTwoPi) * normal_cdf(-b / a) * b *
             (1.0 - c * bs * (1.0 - d * bs / 5.0) / 3.0);
    }
    a /= 2.0;
    for (int i = 0; i < rule.size; ++i) {
      for (const double sign : {-1.0, 1.0}) {
        const double xs = (a * (sign * rule.x[i] + 1.0)) * (a * (sign * rule.x[i] + 1.0));
        const double rs = std::sqrt(1.0 - xs);
        bvn += a * rule.w[i] * std::exp(-(bs / xs + hk) / 2.0) *
               (std::exp(-hk * (1.0 - rs) / (2.0 * (1.0 + rs))) / rs - (1.0 + c * xs * (1.0 + d * xs)));
      }
    }
    bvn = -bvn / kTwoPi;
  }
  if (r > 0.0) return bvn + normal_cdf(-std::max(h, k));
  bvn = -bvn;
  if (k > h) bvn += h < 0.0 ? normal_cdf(k) - normal_cdf(h) : normal_cdf(-h) - normal_cdf(-k);
  return bvn;
}

}  // namespace

double normal_pdf(double x) { return std::exp(-0.5 * x * x) / std::sqrt(kTwoPi); }

double normal_cdf(double x) { return 0.5 * std::erfc(-x * kInvSqrt2); }

double normal_quantile(double p) {
  if (!(p > 0.0)) return p == 0.0 ? -kInf : std::nan("");
  if (!(p < 1.0)) return p == 1.0 ? kInf : std::nan("");
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                                 1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01, -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                 3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  double x;
  if (p < kLow || p > 1.0 - kLow) {
    const double q = std::sqrt(-2.0 * std::log(p < kLow ? p : 1.0 - p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    if (p > kLow) x = -x;
  } else {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  }
  // One Halley step on Phi(x) - p; the tail form of the residual avoids cancellation.
  const double e = p < 0.5 ? normal_cdf(x) - p : (1.0 - p) - normal_cdf(-x);
  const double u = e * std::sqrt(kTwoPi) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

BivariateCdf bivariate_normal_cdf(double h, double k, double rho) {
  BivariateCdf out;
  rho = std::clamp(rho, -1.0, 1.0);
  if (h == -kInf || k == -kInf) return out;
  if (h == kInf && k == kInf) {
    out.value = 1.0;
    return out;
  }
  if (h == kInf) {
    out.value = normal_cdf(k);
    out.d_k = normal_pdf(k);
    return out;
  }
  if (k == kInf) {
    out.value = normal_cdf(h);
    out.d_h = normal_pdf(h);
    return out;
  }
  out.value = std::clamp(bivariate_upper(-h, -k, rho), 0.0, 1.0);
  const double one_minus_r2 = (1.0 - rho) * (1.0 + rho);
  if (one_minus_r2 > 0.0) {
    const double s = std::sqrt(one_minus_r2);
    out.d_h = normal_pdf(h) * normal_cdf((k - rho * h) / s);
    out.d_k = normal_pdf(k) * normal_cdf((h - rho * k) / s);
    out.d_rho = std::exp(-(h * h - 2.0 * rho * h * k + k * k) / (2.0 * one_minus_r2)) / (kTwoPi * s);
  } else if (rho > 0.0) {  // X = Y: P = Phi(min(h, k))
    (h < k ? out.d_h : out.d_k) = normal_pdf(std::min(h, k));
  } else {  // X = -Y: P = max(0, Phi(h) - Phi(-k))
    if (h > -k) {
      out.d_h = normal_pdf(h);
      out.d_k = normal_pdf(k);
    }
  }
  return out;
}

}  // namespace safepilco::learn
