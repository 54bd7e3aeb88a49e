// The feasibility check of a SafePILCO task (docs/algorithm.md §3): the risk each initial
// distribution carries before any policy acts (learn/initial_risk.h), and the exit-4 message
// that names the failing clause and literal in task-file terms. `safepilco train` runs it before
// any rollout, `safepilco tasks --check` prints it.
#ifndef SAFEPILCO_CLI_FEASIBILITY_H_
#define SAFEPILCO_CLI_FEASIBILITY_H_

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "safepilco/cli/task_file.h"
#include "safepilco/learn/initial_risk.h"

namespace safepilco::cli {

struct InitialDistributionRisk {
  std::string name;                        // "initial_state" or "initial_state.extra[i]"
  std::optional<learn::InitialRisk> risk;  // unset: the task leaves its mean or covariance to the random rollouts
};

// Every initial distribution of the task (m_init/S_init first, then the extras), in raw
// coordinates. Empty without a safe set.
std::vector<InitialDistributionRisk> initial_risks(const TaskFile& task);

// "initial_state" for 0, "initial_state.extra[i - 1]" otherwise.
std::string initial_distribution_name(std::size_t distribution);

// A literal as the task file writes it, e.g. "{dim = 1, at_most = 20.5}".
std::string literal_text(const Literal& literal);

// Why the task can only block, and what to change. The first line starts with the task source.
std::string infeasible_message(const TaskFile& task, std::size_t distribution, const learn::InitialRisk& risk);

// SafePILCO mode: throws CliError(kInvalidTask) with infeasible_message() for the first
// distribution the task states (mean and covariance given) whose risk is not below epsilon.
void require_feasible_initial_states(const TaskFile& task);

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_FEASIBILITY_H_
