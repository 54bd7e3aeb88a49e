#include "safepilco/envs/registry.h"

#include <algorithm>
#include <functional>
#include <stdexcept>

#include "safepilco/envs/bas.h"
#include "safepilco/envs/external_env.h"
#include "safepilco/envs/linear_cars.h"
#include "safepilco/envs/mountain_car.h"
#include "safepilco/envs/mujoco_tasks.h"
#include "safepilco/envs/pendulum.h"
#include "safepilco/envs/wrappers.h"

namespace safepilco::envs {
namespace {

using Params = std::map<std::string, std::string>;

void reject_unknown_params(const std::string& task, const Params& params, const std::vector<std::string>& known) {
  for (const auto& [key, value] : params) {
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      throw std::invalid_argument("env '" + task + "': unknown parameter '" + key + "'");
    }
  }
}

std::unique_ptr<Env> make_bas(const EnvOptions& options) {
  reject_unknown_params("bas", options.params, {"exploration"});
  const auto it = options.params.find("exploration");
  if (it == options.params.end() || it->second == "policy") {
    return std::make_unique<Bas>(Bas::Exploration::kPolicy);
  }
  if (it->second == "reference") return std::make_unique<Bas>(Bas::Exploration::kReference);
  throw std::invalid_argument("env 'bas': parameter exploration must be 'policy' or 'reference', not '" + it->second +
                              "'");
}

std::unique_ptr<Env> make_external(const EnvOptions& options) {
  reject_unknown_params("external", options.params, {});
  if (options.command.empty()) {
    throw std::invalid_argument("env 'external': no command given for the child process");
  }
  if (!(options.timeout_s > 0.0)) {
    throw std::invalid_argument("env 'external': the timeout must be positive");
  }
  ExternalEnvConfig config;
  config.command = options.command;
  config.timeout_s = options.timeout_s;
  return std::make_unique<ExternalEnv>(std::move(config));
}

// A task without parameters, constructed as T(args...).
template <typename T, typename... Args>
std::function<std::unique_ptr<Env>(const EnvOptions&)> plain(const char* task, Args... args) {
  return [task, args...](const EnvOptions& options) -> std::unique_ptr<Env> {
    reject_unknown_params(task, options.params, {});
    return std::make_unique<T>(args...);
  };
}

struct Entry {
  TaskInfo info;
  std::function<std::unique_ptr<Env>(const EnvOptions&)> make;
};

const std::vector<Entry>& entries() {
  static const std::vector<Entry> table = {
      {{"mountain-car",
        {"MountainCarContinuous-v0"},
        "MountainCarContinuous-v0: drive an underpowered car up a hill (2 states, 1 action)",
        ""},
       plain<MountainCar>("mountain-car")},
      {{"inverted-pendulum",
        {"InvertedPendulum-v2", "InvertedPendulum-v4"},
        "MuJoCo InvertedPendulum: balance a pole on a cart (4 states, 1 action)",
        ""},
       plain<InvertedPendulum>("inverted-pendulum")},
      {{"pendulum-swingup",
        {"myPendulum"},
        "Pendulum-v0 swing-up from hanging down, the paper's restricted reset (3 states, 1 action)",
        ""},
       plain<Pendulum>("pendulum-swingup", Pendulum::Reset::kSwingUp)},
      {{"double-pendulum",
        {"DoublePendWrapper"},
        "MuJoCo InvertedDoublePendulum, the paper's wrapper: angles from sin/cos, early "
        "termination (6 states, 1 action)",
        ""},
       plain<DoublePendulumTask>("double-pendulum")},
      {{"swimmer", {"Swimmer-v2"}, "MuJoCo Swimmer: three links swimming in a viscous fluid (8 states, 2 actions)", ""},
       plain<Swimmer>("swimmer")},
      {{"safe-cars",
        {"LinearCars", "SafeCars"},
        "LinearCars: avoid a collision at a junction with a coasting car (4 states, 1 action)",
        ""},
       plain<LinearCars>("safe-cars")},
      {{"bas",
        {"BAS", "BASWrapper2"},
        "Building automation, Case Study 2: two zones, common supply air, stochastic "
        "disturbances (7 states, 1 action)",
        "exploration=policy|reference (action space [-1, 1] or the reference's [-10, 10])"},
       make_bas},
      {{"safe-swimmer",
        {"SwimmerWrapper"},
        "Swimmer with the accumulated reward as a pseudo x-position (9 states, 2 actions)",
        ""},
       plain<SafeSwimmer>("safe-swimmer")},
      {{"Pendulum-v0", {}, "gym Pendulum-v0 with its uniform reset (3 states, 1 action)", ""},
       plain<Pendulum>("Pendulum-v0", Pendulum::Reset::kUniform)},
      {{"InvertedDoublePendulum-v2",
        {"InvertedDoublePendulum-v4"},
        "MuJoCo InvertedDoublePendulum as in gym, 11-D observation (11 states, 1 action)",
        ""},
       plain<InvertedDoublePendulum>("InvertedDoublePendulum-v2")},
      {{"external",
        {},
        "a user's environment in a child process (JSON lines, docs/external-env-protocol.md)",
        "(EnvOptions::command: the child's argv; EnvOptions::timeout_s)"},
       make_external},
  };
  return table;
}

bool matches(const TaskInfo& info, const std::string& name) {
  return info.name == name || std::find(info.aliases.begin(), info.aliases.end(), name) != info.aliases.end();
}

}  // namespace

const std::vector<TaskInfo>& task_list() {
  static const std::vector<TaskInfo> list = [] {
    std::vector<TaskInfo> out;
    for (const Entry& entry : entries()) out.push_back(entry.info);
    return out;
  }();
  return list;
}

std::unique_ptr<Env> make_env(const std::string& name, const EnvOptions& options) {
  for (const Entry& entry : entries()) {
    if (!matches(entry.info, name)) continue;
    std::unique_ptr<Env> env = entry.make(options);
    if (options.max_episode_steps) {
      env = std::make_unique<TimeLimit>(std::move(env), *options.max_episode_steps);
    }
    return env;
  }
  std::string known;
  for (const Entry& entry : entries()) known += (known.empty() ? "" : ", ") + entry.info.name;
  throw std::invalid_argument("unknown environment '" + name + "' (known: " + known + ")");
}

}  // namespace safepilco::envs
