#include "eval_output.h"

#include <fmt/format.h>
#include <map>

#include "commands.h"

namespace safepilco::cli {

void add_eval_overrides(CLI::App& cmd, EvalOverrides& overrides) {
  cmd.add_option("--episodes", overrides.episodes, "Episodes (default: the task's evaluation runs)")
      ->check(CLI::Range(1, 100000));
  cmd.add_option("--steps", overrides.steps, "Control decisions per episode (default: the task's evaluation length)")
      ->check(CLI::Range(1, 10000000));
  cmd.add_option("--seed", overrides.seed, "Episode e resets the plant with seed + e")
      ->capture_default_str()
      ->check(seed_validator());
  const std::map<std::string, EvalGate> gates = {{"plain", EvalGate::kPlain},
                                                 {"predictive", EvalGate::kPredictive},
                                                 {"predictive-shrink", EvalGate::kPredictiveShrink}};
  cmd.add_option("--gate", overrides.gate,
                 "plain: the state gate; predictive: also refuse actions whose predicted next state leaves the safe "
                 "set with probability above epsilon (fallback); predictive-shrink: shrink them toward the fallback "
                 "first (needs a blob with a gate model)")
      ->transform(CLI::CheckedTransformer(gates, CLI::ignore_case))
      ->default_str("plain");
  cmd.add_option("--fallback-action", overrides.fallback_action,
                 "The fallback's constant action, one value per action (default 0), inside the plant's bounds")
      ->delimiter(',');
}

EvalOptions apply_overrides(EvalOptions options, const EvalOverrides& overrides) {
  if (overrides.episodes) options.episodes = *overrides.episodes;
  if (overrides.steps) options.steps = *overrides.steps;
  options.seed = overrides.seed;
  options.gate = overrides.gate;
  options.fallback_action = overrides.fallback_action;
  return options;
}

nlohmann::json eval_report_json(const EvalReport& report, const TaskFile& task, const EvalOptions& options) {
  nlohmann::json episodes = nlohmann::json::array();
  for (const EvalEpisode& e : report.episodes) {
    episodes.push_back({{"return", e.episode_return},
                        {"steps", e.steps},
                        {"violations", e.violations},
                        {"interventions", e.interventions},
                        {"terminated", e.terminated}});
  }
  return {{"task", task.config.name},
          {"seed", options.seed},
          {"episodes", episodes},
          {"mean_return", report.mean_return},
          {"std_return", report.std_return},
          {"steps", report.steps},
          {"violations", report.violations},
          {"violating_episodes", report.violating_episodes},
          {"interventions", report.interventions},
          {"gate", options.gate == EvalGate::kPlain
                       ? "plain"
                       : (options.gate == EvalGate::kPredictive ? "predictive" : "predictive-shrink")},
          {"predictive_checks", report.predictive_checks},
          {"predicted_unsafe", report.predicted_unsafe},
          {"shrunk", report.shrunk}};
}

std::string format_eval_report(const EvalReport& report, const TaskFile& task, const EvalOptions& options) {
  std::string out =
      fmt::format("{}: {} episodes x {} steps (SUBS {}), seed {}, device runtime on the host (float32, safety gate)\n",
                  task.config.name, options.episodes, options.steps, task.config.subs, options.seed);
  out += fmt::format("{:>8} {:>12} {:>6} {:>11} {:>14}\n", "episode", "return", "steps", "violations", "interventions");
  for (std::size_t e = 0; e < report.episodes.size(); ++e) {
    const EvalEpisode& episode = report.episodes[e];
    out += fmt::format("{:>8} {:>12.4f} {:>6} {:>11} {:>14}{}\n", e, episode.episode_return, episode.steps,
                       episode.violations, episode.interventions, episode.terminated ? "  (terminated)" : "");
  }
  out += fmt::format(
      "return {:.4f} +- {:.4f}; violations {} steps in {} of {} episodes; gate interventions {} of {} steps\n",
      report.mean_return, report.std_return, report.violations, report.violating_episodes, report.episodes.size(),
      report.interventions, report.steps);
  if (options.gate != EvalGate::kPlain) {
    out += fmt::format("predictive gate ({}): {} steps judged, {} fallbacks, {} shrunk actions\n",
                       options.gate == EvalGate::kPredictive ? "fall back" : "shrink", report.predictive_checks,
                       report.predicted_unsafe, report.shrunk);
  }
  return out;
}

}  // namespace safepilco::cli
