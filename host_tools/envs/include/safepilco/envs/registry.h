// Creating environments by name: every paper task, its gym id as an alias, and "external" (a
// user's environment in a child process, see docs/external-env-protocol.md).
#ifndef SAFEPILCO_ENVS_REGISTRY_H_
#define SAFEPILCO_ENVS_REGISTRY_H_

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "safepilco/envs/env.h"

namespace safepilco::envs {

struct EnvOptions {
  // Task-specific settings, documented in TaskInfo::params. Unknown keys or values throw
  // std::invalid_argument, so that a typo in a task file does not pass silently.
  std::map<std::string, std::string> params;
  // Set: the env is wrapped in a TimeLimit of this many steps (truncated = true at the limit).
  std::optional<int> max_episode_steps;
  // "external" only: the child's command line (argv[0] is searched in PATH) and the reply
  // timeout in seconds.
  std::vector<std::string> command;
  double timeout_s = 30.0;
};

struct TaskInfo {
  std::string name;                  // e.g. "mountain-car"
  std::vector<std::string> aliases;  // e.g. "MountainCarContinuous-v0"
  std::string description;           // one line, for `safepilco tasks`
  std::string params;                // accepted EnvOptions::params, "" if none
};

// Every name make_env accepts, in the paper's order ("external" last).
const std::vector<TaskInfo>& task_list();

// Creates the named environment (a name or an alias from task_list()). Unknown names throw
// std::invalid_argument listing the known ones.
std::unique_ptr<Env> make_env(const std::string& name, const EnvOptions& options = {});

}  // namespace safepilco::envs

#endif  // SAFEPILCO_ENVS_REGISTRY_H_
