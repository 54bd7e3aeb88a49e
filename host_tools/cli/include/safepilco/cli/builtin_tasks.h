// The task files of the paper's eight benchmark tasks, compiled into the binary (generated from
// host_tools/cli/tasks/*.toml), so the CLI works wherever it is installed.
#ifndef SAFEPILCO_CLI_BUILTIN_TASKS_H_
#define SAFEPILCO_CLI_BUILTIN_TASKS_H_

#include <optional>
#include <string_view>
#include <vector>

namespace safepilco::cli {

struct BuiltinTask {
  std::string_view name;
  std::string_view toml;
};

const std::vector<BuiltinTask>& builtin_tasks();
std::optional<std::string_view> builtin_task(std::string_view name);

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_BUILTIN_TASKS_H_
