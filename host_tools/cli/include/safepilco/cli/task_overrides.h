// `--set KEY=VALUE`: changes values of a task file before it is parsed, so that an overridden
// task is validated exactly like a written one (the sweep's and the CI training tests'
// shortened runs, e.g. `--set rollouts.N=2`). KEY is a dotted path of tables ending in a key
// (`rollouts.N`, `safety.epsilon`, `initial_state.covariance`); missing tables are created.
// VALUE is a TOML value (`2`, `0.1`, `[0.5, 0.0]`, `"linear"`, `true`); a bare word is a string.
#ifndef SAFEPILCO_CLI_TASK_OVERRIDES_H_
#define SAFEPILCO_CLI_TASK_OVERRIDES_H_

#include <string>
#include <string_view>
#include <vector>

#include "safepilco/cli/task_file.h"

namespace safepilco::cli {

// The task file's TOML with every override applied, as TOML text that starts with a comment
// naming the source and the overrides (a run directory keeps it as its task.toml). Without
// overrides the text comes back unchanged. A malformed override throws CliError(kUsage);
// malformed TOML in `text` throws CliError(kInvalidTask).
std::string apply_overrides(std::string_view text, const std::string& source,
                            const std::vector<std::string>& overrides);

// "<source> with --set a=1 --set b=2", the source name errors in an overridden task cite.
std::string overridden_source(const std::string& source, const std::vector<std::string>& overrides);

// `task` with the overrides applied and parsed again (the task itself without overrides).
TaskFile override_task(const TaskFile& task, const std::vector<std::string>& overrides);

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_TASK_OVERRIDES_H_
