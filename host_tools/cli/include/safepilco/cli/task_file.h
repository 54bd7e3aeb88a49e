// Task files: TOML descriptions of a learning task (everything the paper's Table 3 varies), read
// into learn::TaskConfig. The format is documented in README.md ("Task files") and by the built-in
// files in host_tools/cli/tasks/, which are compiled into the binary.
#ifndef SAFEPILCO_CLI_TASK_FILE_H_
#define SAFEPILCO_CLI_TASK_FILE_H_

#include <string>
#include <string_view>

#include "safepilco/envs/registry.h"
#include "safepilco/learn/task.h"

namespace safepilco::cli {

struct TaskFile {
  learn::TaskConfig config;
  int state_dim = 0;  // declared in the file, checked against the environment
  int action_dim = 0;
  envs::EnvOptions env_options;  // [env.params]: task-specific environment settings
  std::string description;
  std::string source;  // the path, or "built-in:<name>"
  std::string text;    // the TOML exactly as read; a run directory keeps a copy
};

// Parses and validates; throws CliError(kInvalidTask) naming the source, line and key.
TaskFile parse_task_file(std::string_view text, const std::string& source);

// A built-in task name (see `safepilco tasks`) or a path to a .toml file. A missing or unreadable
// file throws CliError(kInputFile).
TaskFile load_task(const std::string& name_or_path);

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_TASK_FILE_H_
