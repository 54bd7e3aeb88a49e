#include "safepilco/cli/feasibility.h"

#include <cmath>
#include <fmt/format.h>

#include "safepilco/cli/exit_code.h"

namespace safepilco::cli {
namespace {

// Where the trainer takes what the task leaves out (learn/task.h).
std::string defaults_note(const learn::TaskConfig& task, std::size_t distribution) {
  if (distribution > 0 || (task.m_init.size() > 0 && task.S_init.size() > 0)) return "";
  std::string note = " (";
  if (task.m_init.size() == 0) note += "mean: the first state of the random rollouts, or of the log";
  if (task.S_init.size() == 0)
    note += fmt::format("{}covariance: the default 0.1 I in {} coordinates", task.m_init.size() == 0 ? "; " : "",
                        task.normalise_states ? "normalised" : "raw");
  return note + ")";
}

}  // namespace

std::string initial_distribution_name(std::size_t distribution) {
  return distribution == 0 ? "initial_state" : fmt::format("initial_state.extra[{}]", distribution - 1);
}

std::string literal_text(const Literal& literal) {
  const double lo = literal.lo, hi = literal.hi;
  switch (literal.relation) {
    case Relation::kInside: return fmt::format("{{dim = {}, inside = [{:g}, {:g}]}}", literal.dim, lo, hi);
    case Relation::kOutside: return fmt::format("{{dim = {}, outside = [{:g}, {:g}]}}", literal.dim, lo, hi);
    case Relation::kAtMost: return fmt::format("{{dim = {}, at_most = {:g}}}", literal.dim, hi);
    case Relation::kAtLeast: return fmt::format("{{dim = {}, at_least = {:g}}}", literal.dim, lo);
  }
  return "{?}";
}

std::vector<InitialDistributionRisk> initial_risks(const TaskFile& task) {
  const learn::TaskConfig& config = task.config;
  std::vector<InitialDistributionRisk> out;
  if (config.constraints.count == 0) return out;
  // Raw coordinates: the probabilities equal the trainer's in its planning coordinates.
  const learn::SafeRegion region = learn::make_safe_region(config.constraints, task.state_dim);
  std::vector<std::optional<learn::InitialState>> states;
  if (config.m_init.size() > 0 && config.S_init.size() > 0)
    states.push_back(learn::InitialState{config.m_init, config.S_init});
  else
    states.emplace_back();
  for (const learn::InitialState& s : config.extra_initial_states) states.push_back(s);
  for (std::size_t i = 0; i < states.size(); ++i) {
    InitialDistributionRisk r{initial_distribution_name(i), std::nullopt};
    if (states[i]) r.risk = learn::initial_risk(region, *states[i]);
    out.push_back(std::move(r));
  }
  return out;
}

std::string infeasible_message(const TaskFile& task, std::size_t distribution, const learn::InitialRisk& risk) {
  const learn::TaskConfig& config = task.config;
  const std::string name = initial_distribution_name(distribution) + defaults_note(config, distribution);
  std::string text;
  if (std::isnan(risk.risk)) {
    text = fmt::format("{}: infeasible task: the risk of {} is unknown (its mean or covariance is not finite)",
                       task.source, name);
  } else {
    text = fmt::format(
        "{}: infeasible task: {} alone carries a total risk of {:.4g} (the probability of starting "
        "outside the safe set) >= safety.epsilon {:.4g}, so no policy can pass the safety check and "
        "every episode would be blocked",
        task.source, name, risk.risk, config.epsilon);
    if (risk.worst_clause >= 0) {
      const auto c = static_cast<std::size_t>(risk.worst_clause), l = static_cast<std::size_t>(risk.worst_literal);
      const Clause& clause = config.constraints.clauses[c];
      text += fmt::format("\n  most likely to fail: safety.clause[{}] literal {}, probability {:.4g}", c,
                          literal_text(clause.literals[l]), risk.literal_failure[c][l]);
      if (clause.count > 1)
        text += fmt::format(" (the clause fails when all {} of its literals fail: probability {:.4g})", clause.count,
                            risk.clause_failure[c]);
    }
  }
  const std::string where = distribution == 0 ? "initial_state" : initial_distribution_name(distribution);
  text += fmt::format(
      "\n  change the task: give the reset's real spread as {0}.covariance (and its mean as {0}.mean), "
      "move the mean further inside the safe set, or relax the safe set or safety.epsilon",
      where);
  return text;
}

void require_feasible_initial_states(const TaskFile& task) {
  if (task.config.mode != learn::Mode::kSafePilco) return;
  const std::vector<InitialDistributionRisk> risks = initial_risks(task);
  for (std::size_t i = 0; i < risks.size(); ++i) {
    if (risks[i].risk && !risks[i].risk->feasible(task.config.epsilon))
      throw CliError(ExitCode::kInvalidTask, infeasible_message(task, i, *risks[i].risk));
  }
}

}  // namespace safepilco::cli
