// safepilco tasks: the built-in task files.
#include <cstdio>
#include <fmt/format.h>

#include "commands.h"
#include "safepilco/cli/builtin_tasks.h"
#include "safepilco/cli/exit_code.h"
#include "safepilco/cli/task_file.h"

namespace safepilco::cli {

void add_tasks_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("tasks", "List the built-in tasks (or print one task file with --show NAME)");
  auto show = std::make_shared<std::string>();
  cmd->add_option("--show", *show, "Print the TOML of this built-in task (a starting point for your own)");
  cmd->callback([show] {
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
      std::printf("%s\n", fmt::format("{:<18} {:<5} {:<11} {}", task.name, fmt::format("{}/{}", file.state_dim, file.action_dim),
                                      safe ? "safe-pilco" : "pilco", file.description)
                              .c_str());
    }
  });
}

}  // namespace safepilco::cli
