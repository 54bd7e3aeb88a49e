// safepilco tasks: the built-in task files, and the feasibility check of a task.
#include <cstdio>
#include <fmt/format.h>

#include "commands.h"
#include "safepilco/cli/builtin_tasks.h"
#include "safepilco/cli/exit_code.h"
#include "safepilco/cli/feasibility.h"
#include "safepilco/cli/task_file.h"

namespace safepilco::cli {
namespace {

void print(const std::string& line) { std::printf("%s\n", line.c_str()); }

// tasks --check: the initial risk per distribution, clause and literal; throws the infeasible
// task's message (exit 4) after printing everything.
void check(const std::string& name_or_path) {
  const TaskFile task = load_task(name_or_path);
  const learn::TaskConfig& config = task.config;
  const bool safe = config.mode == learn::Mode::kSafePilco;
  print(fmt::format("{}: task '{}', mode {}", task.source, config.name, safe ? "safe-pilco" : "pilco"));
  const std::vector<InitialDistributionRisk> risks = initial_risks(task);
  if (risks.empty()) {
    print("no safe set: nothing to check");
    return;
  }
  if (safe)
    print(fmt::format("a policy can pass the safety check only if the initial risk is below epsilon {:g}",
                      config.epsilon));
  else
    print("pilco mode: the risk is reported, nothing is blocked");
  std::optional<std::size_t> infeasible;
  for (std::size_t i = 0; i < risks.size(); ++i) {
    const InitialDistributionRisk& r = risks[i];
    if (!r.risk) {
      print(fmt::format(
          "{}: needs the random rollouts (the task gives no {}); `safepilco train` checks it after them", r.name,
          config.m_init.size() == 0 ? (config.S_init.size() == 0 ? "mean and no covariance" : "mean") : "covariance"));
      continue;
    }
    const bool ok = !safe || r.risk->feasible(config.epsilon);
    if (!ok && !infeasible) infeasible = i;
    print(fmt::format("{}: initial risk {:.4g}{}", r.name, r.risk->risk,
                      safe ? (ok ? ": feasible" : ": INFEASIBLE") : ""));
    for (std::size_t c = 0; c < r.risk->clause_failure.size(); ++c) {
      const Clause& clause = config.constraints.clauses[c];
      print(fmt::format("  safety.clause[{}] fails with probability {:.4g}", c, r.risk->clause_failure[c]));
      for (std::size_t l = 0; l < r.risk->literal_failure[c].size(); ++l)
        print(fmt::format("    literal {} fails with probability {:.4g}", literal_text(clause.literals[l]),
                          r.risk->literal_failure[c][l]));
    }
  }
  if (infeasible)
    throw CliError(ExitCode::kInvalidTask, infeasible_message(task, *infeasible, *risks[*infeasible].risk));
}

}  // namespace

void add_tasks_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "tasks", "List the built-in tasks (or print one task file with --show NAME, or check one with --check TASK)");
  auto show = std::make_shared<std::string>();
  auto check_task = std::make_shared<std::string>();
  cmd->add_option("--show", *show, "Print the TOML of this built-in task (a starting point for your own)");
  cmd->add_option("--check", *check_task,
                  "Print the risk each initial distribution of a task file or built-in task carries before any "
                  "policy acts; exit 4 if one is not below epsilon (every episode would be blocked)");
  cmd->callback([show, check_task] {
    if (!check_task->empty()) return check(*check_task);
    if (!show->empty()) {
      const std::optional<std::string_view> text = builtin_task(*show);
      if (!text) throw CliError(ExitCode::kUsage, "no built-in task '" + *show + "' (see `safepilco tasks`)");
      std::fwrite(text->data(), 1, text->size(), stdout);
      return;
    }
    std::printf("%-18s %-5s %-11s %s\n", "NAME", "D/U", "MODE", "DESCRIPTION");
    for (const BuiltinTask& task : builtin_tasks()) {
      const TaskFile file = parse_task_file(task.toml, "built-in:" + std::string(task.name));
      const bool safe = file.config.mode == learn::Mode::kSafePilco;
      std::printf("%s\n", fmt::format("{:<18} {:<5} {:<11} {}", task.name,
                                      fmt::format("{}/{}", file.state_dim, file.action_dim),
                                      safe ? "safe-pilco" : "pilco", file.description)
                              .c_str());
    }
  });
}

}  // namespace safepilco::cli
