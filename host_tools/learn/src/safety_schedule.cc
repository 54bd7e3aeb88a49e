#include "safepilco/learn/safety_schedule.h"

#include <cmath>
#include <stdexcept>

namespace safepilco::learn {

SafetyDecision safety_check(double predicted_risk, double xi, const SafetySchedule& schedule) {
  if (!(schedule.epsilon > 0.0 && schedule.epsilon <= 1.0))
    throw std::invalid_argument("safety schedule: epsilon must be in (0, 1]");
  if (!(schedule.increase > 1.0) || !std::isfinite(schedule.increase))
    throw std::invalid_argument("safety schedule: the xi increase factor must be > 1");
  if (!(schedule.decrease > 0.0 && schedule.decrease <= 1.0))
    throw std::invalid_argument("safety schedule: the xi decrease factor must be in (0, 1]");
  if (!(schedule.relax_fraction >= 0.0 && schedule.relax_fraction <= 1.0))
    throw std::invalid_argument("safety schedule: relax_fraction must be in [0, 1]");
  if (!(xi > 0.0) || !std::isfinite(xi)) throw std::invalid_argument("safety schedule: xi must be positive");
  // A NaN risk fails every comparison below and blocks: unknown risk is treated as too high.
  if (predicted_risk < schedule.relax_fraction * schedule.epsilon)
    return {SafetyVerdict::kAcceptAndRelax, schedule.decrease * xi};
  if (certified(predicted_risk, schedule.epsilon)) return {SafetyVerdict::kAccept, xi};
  return {SafetyVerdict::kBlock, schedule.increase * xi};
}

const char* to_string(SafetyVerdict verdict) {
  switch (verdict) {
    case SafetyVerdict::kBlock: return "blocked";
    case SafetyVerdict::kAccept: return "accepted";
    case SafetyVerdict::kAcceptAndRelax: return "accepted_relaxed";
  }
  return "unknown";
}

IterationVerdict iteration_verdict(SafetyVerdict verdict) {
  switch (verdict) {
    case SafetyVerdict::kBlock: return IterationVerdict::kBlocked;
    case SafetyVerdict::kAccept: return IterationVerdict::kAccepted;
    case SafetyVerdict::kAcceptAndRelax: return IterationVerdict::kAcceptedRelaxed;
  }
  return IterationVerdict::kBlocked;
}

const char* to_string(IterationVerdict verdict) {
  switch (verdict) {
    case IterationVerdict::kExecuted: return "executed";
    case IterationVerdict::kAccepted: return to_string(SafetyVerdict::kAccept);
    case IterationVerdict::kAcceptedRelaxed: return to_string(SafetyVerdict::kAcceptAndRelax);
    case IterationVerdict::kBlocked: return to_string(SafetyVerdict::kBlock);
  }
  return "unknown";
}

std::optional<IterationVerdict> parse_iteration_verdict(std::string_view name) {
  for (const IterationVerdict v : {IterationVerdict::kExecuted, IterationVerdict::kAccepted,
                                   IterationVerdict::kAcceptedRelaxed, IterationVerdict::kBlocked}) {
    if (name == to_string(v)) return v;
  }
  return std::nullopt;
}

}  // namespace safepilco::learn
