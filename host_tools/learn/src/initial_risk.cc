#include "safepilco/learn/initial_risk.h"

#include <cmath>
#include <string>
#include <utility>

namespace safepilco::learn {
namespace {

double failure(std::vector<std::vector<IntervalLiteral>> clauses, const InitialState& x0) {
  return 1.0 - safe_mass(SafeRegion{std::move(clauses)}, x0.mean, x0.cov, /*with_gradient=*/false).value;
}

std::string describe(std::size_t distribution, const InitialRisk& r, double epsilon) {
  std::string text = "initial state distribution " + std::to_string(distribution) + ": ";
  if (std::isnan(r.risk)) return text + "risk unknown (its mean or covariance is not finite)";
  text += "risk " + std::to_string(r.risk) + " >= epsilon " + std::to_string(epsilon);
  if (r.worst_clause >= 0) {
    const auto c = static_cast<std::size_t>(r.worst_clause), l = static_cast<std::size_t>(r.worst_literal);
    text += " (clause " + std::to_string(c) + " literal " + std::to_string(l) + " fails with probability " +
            std::to_string(r.literal_failure[c][l]) + ")";
  }
  return text;
}

}  // namespace

InitialRisk initial_risk(const SafeRegion& region, const InitialState& x0) {
  InitialRisk out;
  // A non-finite distribution has no meaningful mass; NaN makes feasible() false.
  if (!x0.mean.allFinite() || !x0.cov.allFinite()) {
    out.risk = std::nan("");
    return out;
  }
  out.risk = failure(region.clauses, x0);
  for (std::size_t c = 0; c < region.clauses.size(); ++c) {
    const std::vector<IntervalLiteral>& clause = region.clauses[c];
    out.clause_failure.push_back(failure({clause}, x0));
    std::vector<double>& literals = out.literal_failure.emplace_back();
    for (const IntervalLiteral& literal : clause) literals.push_back(failure({{literal}}, x0));
    if (out.worst_clause < 0 || out.clause_failure[c] > out.clause_failure[static_cast<std::size_t>(out.worst_clause)])
      out.worst_clause = static_cast<int>(c);
  }
  if (out.worst_clause >= 0) {
    const std::vector<double>& literals = out.literal_failure[static_cast<std::size_t>(out.worst_clause)];
    out.worst_literal = 0;
    for (std::size_t l = 1; l < literals.size(); ++l)
      if (literals[l] > literals[static_cast<std::size_t>(out.worst_literal)]) out.worst_literal = static_cast<int>(l);
  }
  return out;
}

InfeasibleInitialState::InfeasibleInitialState(std::size_t distribution, InitialRisk risk, double epsilon)
    : std::runtime_error(describe(distribution, risk, epsilon)),
      distribution_(distribution),
      risk_(std::move(risk)),
      epsilon_(epsilon) {}

}  // namespace safepilco::learn
