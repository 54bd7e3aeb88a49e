#include "safepilco/learn/safe_probability.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include "mvn_qmc.h"
#include "safepilco/learn/gaussian.h"

namespace safepilco::learn {
namespace {

std::vector<Interval> complement(const std::vector<Interval>& set) {
  std::vector<Interval> out;
  double start = -kInf;
  for (const Interval& in : set) {
    if (in.lo > start) out.push_back({start, in.lo});
    start = in.hi;
  }
  if (start < kInf) out.push_back({start, kInf});
  return out;
}

std::vector<Interval> intersect(const std::vector<Interval>& x, const std::vector<Interval>& y) {
  std::vector<Interval> out;
  for (const Interval& a : x)
    for (const Interval& b : y) {
      const double lo = std::max(a.lo, b.lo), hi = std::min(a.hi, b.hi);
      if (lo < hi) out.push_back({lo, hi});
    }
  std::sort(out.begin(), out.end(), [](const Interval& a, const Interval& b) { return a.lo < b.lo; });
  return out;
}

std::vector<Interval> literal_set(const Literal& literal, double lo, double hi) {
  switch (literal.relation) {
    case Relation::kInside: return {{lo, hi}};
    case Relation::kOutside: return {{-kInf, lo}, {hi, kInf}};
    case Relation::kAtMost: return {{-kInf, hi}};
    case Relation::kAtLeast: return {{lo, kInf}};
  }
  return {};
}

// 1-D: Phi differences. Derivatives via z = (c - m)/s: dz/dm = -1/s, dz/dS = -z/(2 S).
double interval_probability(int d, const Interval& in, const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov,
                            double weight, Eigen::VectorXd* d_mean, Eigen::MatrixXd* d_cov) {
  const double var = std::max(cov(d, d), kMinRiskVariance);
  const double s = std::sqrt(var);
  double p = 0.0, dm = 0.0, ds = 0.0;
  for (const auto& [bound, sign] : {std::pair{in.hi, 1.0}, std::pair{in.lo, -1.0}}) {
    if (bound == kInf) p += sign;
    if (!std::isfinite(bound)) continue;
    const double z = (bound - mean(d)) / s;
    p += sign * normal_cdf(z);
    dm -= sign * normal_pdf(z) / s;
    ds -= sign * normal_pdf(z) * z / (2.0 * var);
  }
  if (d_mean) (*d_mean)(d) += weight * dm;
  if (d_cov) (*d_cov)(d, d) += weight * ds;
  return p;
}

// 2-D: inclusion–exclusion over the four corners of the rectangle.
double rectangle_probability(int d0, int d1, const Interval& x0, const Interval& x1, const Eigen::VectorXd& mean,
                             const Eigen::MatrixXd& cov, double weight, Eigen::VectorXd* d_mean,
                             Eigen::MatrixXd* d_cov) {
  const double v0 = std::max(cov(d0, d0), kMinRiskVariance), v1 = std::max(cov(d1, d1), kMinRiskVariance);
  const double s0 = std::sqrt(v0), s1 = std::sqrt(v1);
  const double rho = std::clamp(cov(d0, d1) / (s0 * s1), -1.0, 1.0);
  auto standardise = [](double c, double m, double s) { return std::isfinite(c) ? (c - m) / s : c; };
  double p = 0.0;
  for (const auto& [c0, sign0] : {std::pair{x0.hi, 1.0}, std::pair{x0.lo, -1.0}}) {
    for (const auto& [c1, sign1] : {std::pair{x1.hi, 1.0}, std::pair{x1.lo, -1.0}}) {
      const double h = standardise(c0, mean(d0), s0), k = standardise(c1, mean(d1), s1);
      const BivariateCdf f = bivariate_normal_cdf(h, k, rho);
      const double sign = sign0 * sign1;
      p += sign * f.value;
      const double w = weight * sign;
      if (d_mean) {
        (*d_mean)(d0) -= w * f.d_h / s0;
        (*d_mean)(d1) -= w * f.d_k / s1;
      }
      if (d_cov) {
        const double dh = std::isfinite(h) ? f.d_h * h : 0.0, dk = std::isfinite(k) ? f.d_k * k : 0.0;
        (*d_cov)(d0, d0) -= w * (dh + f.d_rho * rho) / (2.0 * v0);
        (*d_cov)(d1, d1) -= w * (dk + f.d_rho * rho) / (2.0 * v1);
        const double off = w * f.d_rho / (2.0 * s0 * s1);
        (*d_cov)(d0, d1) += off;
        (*d_cov)(d1, d0) += off;
      }
    }
  }
  return p;
}

// The conjunction of literals as, per involved dimension, a union of disjoint intervals.
using DimensionSets = std::map<int, std::vector<Interval>>;

double conjunction_probability(const DimensionSets& sets, const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov,
                               double weight, Eigen::VectorXd* d_mean, Eigen::MatrixXd* d_cov, double* error,
                               const QmcOptions& qmc) {
  std::vector<int> dims;
  std::vector<const std::vector<Interval>*> choices;
  for (const auto& [dim, set] : sets) {
    if (set.empty()) return 0.0;
    dims.push_back(dim);
    choices.push_back(&set);
  }
  if (dims.empty()) return 1.0;
  // Sum over the product of disjoint interval choices (each choice is one box).
  std::vector<std::size_t> pick(dims.size(), 0);
  std::vector<Interval> box(dims.size());
  double p = 0.0;
  for (;;) {
    for (std::size_t i = 0; i < dims.size(); ++i) box[i] = (*choices[i])[pick[i]];
    p += box_probability(dims, box, mean, cov, weight, d_mean, d_cov, error, qmc);
    std::size_t i = 0;
    while (i < dims.size() && ++pick[i] == choices[i]->size()) pick[i++] = 0;
    if (i == dims.size()) break;
  }
  return p;
}

}  // namespace

SafeRegion make_safe_region(const SafeSet& set, int state_dim, const Eigen::VectorXd& mean,
                            const Eigen::VectorXd& std) {
  const bool normalise = mean.size() > 0 || std.size() > 0;
  if (normalise && (mean.size() != state_dim || std.size() != state_dim))
    throw std::invalid_argument("safe set normalisation: mean and std must have the state dimension " +
                                std::to_string(state_dim));
  if (set.count > kMaxClauses) throw std::invalid_argument("safe set: more clauses than kMaxClauses");
  SafeRegion region;
  for (int c = 0; c < set.count; ++c) {
    const Clause& clause = set.clauses[c];
    const std::string where = "safe set clause " + std::to_string(c);
    if (clause.count > kMaxLiteralsPerClause) throw std::invalid_argument(where + ": too many literals");
    std::vector<IntervalLiteral> literals;
    for (int l = 0; l < clause.count; ++l) {
      const Literal& literal = clause.literals[l];
      const std::string at = where + " literal " + std::to_string(l);
      if (literal.dim >= state_dim)
        throw std::invalid_argument(at + ": dimension " + std::to_string(literal.dim) + " >= state dimension " +
                                    std::to_string(state_dim));
      double lo = literal.lo, hi = literal.hi;
      const bool uses_lo = literal.relation != Relation::kAtMost, uses_hi = literal.relation != Relation::kAtLeast;
      if ((uses_lo && !std::isfinite(lo)) || (uses_hi && !std::isfinite(hi)))
        throw std::invalid_argument(at + ": non-finite bound");
      if (uses_lo && uses_hi && !(lo <= hi)) throw std::invalid_argument(at + ": lower bound above upper bound");
      if (normalise) {
        const double s = std(literal.dim);
        if (!(s > 0.0) || !std::isfinite(s) || !std::isfinite(mean(literal.dim)))
          throw std::invalid_argument(at + ": normalisation std must be positive and finite");
        lo = (lo - mean(literal.dim)) / s;
        hi = (hi - mean(literal.dim)) / s;
      }
      literals.push_back({literal.dim, literal_set(literal, lo, hi)});
    }
    region.clauses.push_back(std::move(literals));
  }
  return region;
}

bool contains(const SafeRegion& region, const Eigen::VectorXd& x) {
  return std::all_of(region.clauses.begin(), region.clauses.end(), [&](const auto& clause) {
    return std::any_of(clause.begin(), clause.end(), [&](const IntervalLiteral& literal) {
      const double v = x(literal.dim);
      return std::any_of(literal.holds.begin(), literal.holds.end(),
                         [v](const Interval& in) { return in.lo <= v && v <= in.hi; });
    });
  });
}

double box_probability(const std::vector<int>& dims, const std::vector<Interval>& box, const Eigen::VectorXd& mean,
                       const Eigen::MatrixXd& cov, double weight, Eigen::VectorXd* d_mean, Eigen::MatrixXd* d_cov,
                       double* error, const QmcOptions& qmc) {
  const std::size_t k = dims.size();
  if (k == 1) return interval_probability(dims[0], box[0], mean, cov, weight, d_mean, d_cov);
  if (k == 2) return rectangle_probability(dims[0], dims[1], box[0], box[1], mean, cov, weight, d_mean, d_cov);
  Eigen::VectorXd lo(k), hi(k), m(k);
  Eigen::MatrixXd s(k, k);
  for (std::size_t i = 0; i < k; ++i) {
    lo(i) = box[i].lo;
    hi(i) = box[i].hi;
    m(i) = mean(dims[i]);
    for (std::size_t j = 0; j < k; ++j) s(i, j) = cov(dims[i], dims[j]);
    s(i, i) = std::max(s(i, i), kMinRiskVariance);
  }
  const detail::MvnBox r = detail::mvn_box_qmc(lo, hi, m, s, d_mean || d_cov, qmc);
  if (error) *error = std::hypot(*error, weight * r.error);
  for (std::size_t i = 0; i < k; ++i) {
    if (d_mean) (*d_mean)(dims[i]) += weight * r.d_mean(i);
    for (std::size_t j = 0; j < k && d_cov; ++j) (*d_cov)(dims[i], dims[j]) += weight * r.d_cov(i, j);
  }
  return r.value;
}

SafeMass safe_mass(const SafeRegion& region, const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov,
                   bool with_gradient, const QmcOptions& qmc) {
  const Eigen::Index D = mean.size();
  SafeMass out;
  out.d_mean = Eigen::VectorXd::Zero(D);
  out.d_cov = Eigen::MatrixXd::Zero(D, D);
  if (region.empty()) return out;
  Eigen::VectorXd* dm = with_gradient ? &out.d_mean : nullptr;
  Eigen::MatrixXd* ds = with_gradient ? &out.d_cov : nullptr;
  // q = sum over clause subsets C of (-1)^|C| P(every literal of every clause in C fails).
  const std::size_t clauses = region.clauses.size();
  double q = 0.0;
  for (unsigned long subset = 0; subset < (1ul << clauses); ++subset) {
    DimensionSets fails;
    int parity = 0;
    for (std::size_t c = 0; c < clauses; ++c) {
      if (!(subset & (1ul << c))) continue;
      ++parity;
      for (const IntervalLiteral& literal : region.clauses[c]) {
        const std::vector<Interval> not_holds = complement(literal.holds);
        auto [it, inserted] = fails.try_emplace(literal.dim, not_holds);
        if (!inserted) it->second = intersect(it->second, not_holds);
      }
    }
    const double sign = parity % 2 ? -1.0 : 1.0;
    q += sign * conjunction_probability(fails, mean, cov, sign, dm, ds, &out.error, qmc);
  }
  out.value = std::clamp(q, 0.0, 1.0);
  return out;
}

}  // namespace safepilco::learn
