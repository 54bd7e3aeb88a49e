#include "safepilco/cli/pil_comparison.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace safepilco::cli {
namespace {

bool returns_agree(double host, double device) {
  return std::fabs(host - device) <= kPilReturnTolerance * std::max(1.0, std::fabs(host));
}

PilEpisodeComparison compare_traces(const EvalEpisode& host, const EvalEpisode& device) {
  PilEpisodeComparison c;
  c.returns_agree = returns_agree(host.episode_return, device.episode_return);
  c.lengths_agree = host.steps == device.steps && host.trace.size() == device.trace.size();
  const std::size_t steps = std::min(host.trace.size(), device.trace.size());
  for (std::size_t t = 0; t < steps; ++t) {
    const EvalStep& h = host.trace[t];
    const EvalStep& d = device.trace[t];
    if (c.first_action_difference < 0) {
      for (std::size_t a = 0; a < std::max(h.action.size(), d.action.size()); ++a) {
        if (a >= h.action.size() || a >= d.action.size()) {
          c.first_action_difference = static_cast<int>(t);
          break;
        }
        const double difference = std::fabs(static_cast<double>(h.action[a]) - static_cast<double>(d.action[a]));
        if (difference > kPilActionTolerance * std::max(1.0, std::fabs(static_cast<double>(h.action[a])))) {
          c.first_action_difference = static_cast<int>(t);
          c.action_difference = difference;
          break;
        }
      }
    }
    if (c.first_intervention_difference < 0 && h.intervened != d.intervened) {
      c.first_intervention_difference = static_cast<int>(t);
      c.device_intervened_there = d.intervened;
    }
  }
  c.interventions_agree = host.interventions == device.interventions && c.first_intervention_difference < 0;
  // A step only one of them ran counts as a difference of the intervention sequence too.
  if (c.interventions_agree && !c.lengths_agree) {
    const std::vector<EvalStep>& longer = host.trace.size() > device.trace.size() ? host.trace : device.trace;
    for (std::size_t t = steps; t < longer.size(); ++t) {
      if (longer[t].intervened) {
        c.interventions_agree = false;
        c.first_intervention_difference = static_cast<int>(t);
        c.device_intervened_there = &longer == &device.trace;
        break;
      }
    }
  }
  for (const int step :
       {c.first_action_difference, c.first_intervention_difference, c.lengths_agree ? -1 : static_cast<int>(steps)}) {
    if (step >= 0 && (c.first_difference < 0 || step < c.first_difference)) c.first_difference = step;
  }
  return c;
}

// The first step where the gates' verdicts differ, when both judged the policy's action there
// with risks within kPilRiskTolerance of epsilon; else -1.
int tipped_decision(const EvalEpisode& host, const EvalEpisode& device, double epsilon) {
  const std::size_t steps = std::min(host.trace.size(), device.trace.size());
  for (std::size_t t = 0; t < steps; ++t) {
    const EvalStep& h = host.trace[t];
    const EvalStep& d = device.trace[t];
    if (h.intervened == d.intervened) continue;
    const bool at_threshold = std::fabs(h.predicted_risk - epsilon) <= kPilRiskTolerance &&
                              std::fabs(d.predicted_risk - epsilon) <= kPilRiskTolerance;  // false for NaN
    return at_threshold ? static_cast<int>(t) : -1;
  }
  return -1;
}

// The episode's first `steps` steps, its intervention count theirs (its return is not compared).
EvalEpisode prefix(const EvalEpisode& episode, int steps) {
  EvalEpisode part;
  part.trace.assign(episode.trace.begin(), episode.trace.begin() + steps);
  part.steps = steps;
  for (const EvalStep& step : part.trace) part.interventions += step.intervened ? 1 : 0;
  return part;
}

PilEpisodeComparison compare_episode(const EvalEpisode& host, const EvalEpisode& device, double epsilon) {
  const int tipped = tipped_decision(host, device, epsilon);
  if (tipped < 0) return compare_traces(host, device);
  PilEpisodeComparison c = compare_traces(prefix(host, tipped), prefix(device, tipped));
  c.tipped_step = tipped;
  c.actions_agree = c.first_action_difference < 0;
  c.host_risk = host.trace[static_cast<std::size_t>(tipped)].predicted_risk;
  c.device_risk = device.trace[static_cast<std::size_t>(tipped)].predicted_risk;
  return c;
}

}  // namespace

bool PilComparison::agree() const {
  return episode_counts_agree &&
         std::all_of(episodes.begin(), episodes.end(), [](const PilEpisodeComparison& e) { return e.agree(); });
}

std::string PilComparison::disagreement(const EvalReport& host, const EvalReport& device) const {
  if (!episode_counts_agree) {
    return fmt::format("the host ran {} episodes, the device {}", host.episodes.size(), device.episodes.size());
  }
  for (std::size_t e = 0; e < episodes.size(); ++e) {
    const PilEpisodeComparison& c = episodes[e];
    if (c.agree()) continue;
    const EvalEpisode& h = host.episodes[e];
    const EvalEpisode& d = device.episodes[e];
    std::vector<std::string> parts;
    if (!c.interventions_agree) {
      std::string part =
          fmt::format("gate interventions differ (host {}, device {})", h.interventions, d.interventions);
      if (c.first_intervention_difference >= 0) {
        part += fmt::format(", first at step {}, where the {}'s gate intervened and the {}'s did not",
                            c.first_intervention_difference, c.device_intervened_there ? "device" : "host",
                            c.device_intervened_there ? "host" : "device");
        const auto t = static_cast<std::size_t>(c.first_intervention_difference);
        if (t < h.trace.size() && t < d.trace.size() &&
            (std::isfinite(h.trace[t].predicted_risk) || std::isfinite(d.trace[t].predicted_risk))) {
          part += fmt::format(" (predicted risk of the policy's action: host {:.7g}, device {:.7g})",
                              h.trace[t].predicted_risk, d.trace[t].predicted_risk);
        }
      }
      parts.push_back(part);
    }
    if (!c.returns_agree) {
      parts.push_back(
          fmt::format("returns differ beyond the float32 tolerance ({:.0e} relative): host {:.6g}, device {:.6g}",
                      kPilReturnTolerance, h.episode_return, d.episode_return));
    }
    if (!c.lengths_agree) parts.push_back(fmt::format("lengths differ: host {} steps, device {}", h.steps, d.steps));
    if (!c.actions_agree) {
      parts.push_back(fmt::format("actions differ before the verdict at the threshold (step {})", c.tipped_step));
    }
    std::string text = fmt::format("episode {}: ", e);
    for (std::size_t p = 0; p < parts.size(); ++p) text += (p == 0 ? "" : "; ") + parts[p];
    if (c.first_difference >= 0) {
      text += fmt::format("; first differing step {}", c.first_difference);
      if (c.first_difference == c.first_action_difference) {
        text += fmt::format(" (actions differ by {:.3e}, above {:.0e})", c.action_difference, kPilActionTolerance);
      }
    }
    return text;
  }
  return "";
}

PilComparison compare_device_with_host(const EvalReport& host, const EvalReport& device, double epsilon) {
  PilComparison comparison;
  comparison.episode_counts_agree = host.episodes.size() == device.episodes.size();
  for (std::size_t e = 0; e < std::min(host.episodes.size(), device.episodes.size()); ++e) {
    comparison.episodes.push_back(compare_episode(host.episodes[e], device.episodes[e], epsilon));
  }
  return comparison;
}

}  // namespace safepilco::cli
