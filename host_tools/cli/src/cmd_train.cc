// safepilco train TASK: a PILCO / SafePILCO run into a run directory (run_directory.h).
#include <filesystem>
#include <limits>
#include <fmt/format.h>

#include "commands.h"
#include "interrupt.h"
#include "safepilco/cli/atomic_file.h"
#include "safepilco/cli/evaluation.h"
#include "safepilco/cli/exit_code.h"
#include "safepilco/cli/feasibility.h"
#include "safepilco/cli/run_directory.h"
#include "safepilco/cli/task_file.h"
#include "safepilco/cli/task_overrides.h"
#include "safepilco/envs/external_env.h"
#include "safepilco/learn/initial_risk.h"
#include "safepilco/learn/json.h"
#include "safepilco/learn/train_from_data.h"
#include "safepilco/learn/trainer.h"
#include "training_session.h"

namespace safepilco::cli {
namespace {

struct TrainArgs {
  std::string task;
  std::optional<std::uint64_t> seed;
  std::string out;
  std::string from_log;
  std::vector<std::string> overrides;  // --set KEY=VALUE
  bool resume = false;
  bool quiet = false;
};

// A previous run in `directory`, to continue.
struct Resumed {
  learn::TrainingState state;
  RunTimes times;
  bool complete = false;
  std::uint64_t seed = 0;  // the run's seed: run.json's for a complete run, else the checkpoint's
};

Resumed load_resumable(const std::string& directory) {
  const std::string run_json = run_path(directory, run_file::kRun);
  Resumed resumed;
  // run.json is missing when writing it failed (e.g. a full disk) after the first checkpoint.
  if (std::filesystem::exists(run_json)) {
    const nlohmann::json run = load_run_json(directory, run_file::kRun);
    resumed.complete = string_field(run, "status", run_json) == "complete";
    resumed.seed = seed_field(run, "seed", run_json);
    const nlohmann::json summary = run.value("summary", nlohmann::json::object());
    const double most = std::numeric_limits<double>::max();
    resumed.times.wall_s = number_field(summary, "wall_time_s", run_json + ": summary", 0.0, most);
    // A run.json from before cpu_time_s (or with it null): the CPU time stays unknown.
    const auto cpu = summary.find("cpu_time_s");
    resumed.times.cpu_s =
        cpu != summary.end() && !cpu->is_null()
            ? std::optional<double>(number_field(summary, "cpu_time_s", run_json + ": summary", 0.0, most))
            : std::nullopt;
    if (resumed.complete) return resumed;
  }
  const std::string checkpoint = run_path(directory, run_file::kCheckpoint);
  if (!std::filesystem::exists(checkpoint)) {
    throw CliError(ExitCode::kInputFile, directory + ": nothing to resume yet (no " + run_file::kCheckpoint +
                                             "; the run stopped before its random rollouts completed)");
  }
  try {
    resumed.state = learn::training_state_from_json(load_run_json(directory, run_file::kCheckpoint));
  } catch (const std::invalid_argument& error) {
    throw CliError(ExitCode::kInputFile, checkpoint + ": " + error.what());
  } catch (const nlohmann::json::exception& error) {
    throw CliError(ExitCode::kInputFile, checkpoint + ": " + error.what());
  }
  resumed.seed = resumed.state.seed;
  return resumed;
}

// Creates and locks the run directory of a new run; the caller holds the lock to the end.
std::unique_ptr<RunDirectoryLock> prepare_new_run(const std::string& directory, const TaskFile& task) {
  check_new_run_directory(directory);
  ensure_writable_directory(directory);
  auto lock = std::make_unique<RunDirectoryLock>(directory);
  if (std::filesystem::exists(run_path(directory, run_file::kRun))) {
    throw CliError(ExitCode::kOutput,
                   directory + " already holds a run; continue it with --resume, or choose another --out");
  }
  write_file_atomically(run_path(directory, run_file::kTask), task.text);
  return lock;
}

// The trainer's check failed on a distribution it derived from the data: run.json and the log
// record why, and the exit code is the one of an infeasible task file.
[[noreturn]] void stop_infeasible(TrainingSession& session, const TaskFile& task,
                                  const learn::InfeasibleInitialState& e) {
  const std::string message = infeasible_message(task, e.distribution(), e.risk());
  session.infeasible(message);
  throw CliError(ExitCode::kInvalidTask, message);
}

// The logged plant data of --from-log, checked against the task's plant.
envs::TransitionDataset load_log(const std::string& path, const envs::Env& plant) {
  const envs::TransitionDataset data = read_transitions_file(path, "CSV log");
  const Eigen::Index D = plant.observation_space().dim(), U = plant.action_space().dim();
  if (data.state_dim() != D || data.action_dim() != U) {
    throw CliError(ExitCode::kMismatch,
                   fmt::format("{}: {} state and {} action columns, the task's plant has {} and {}", path,
                               data.state_dim(), data.action_dim(), D, U));
  }
  return data;
}

// train --from-log: one offline iteration on logged data (learn/train_from_data.h).
void run_from_log(const TrainArgs& args) {
  if (args.resume)
    throw CliError(ExitCode::kUsage, "--from-log trains in one step; it cannot be combined with --resume");
  if (args.task.empty()) throw CliError(ExitCode::kUsage, "train needs a TASK (a task file or a built-in name)");
  const TaskFile task = override_task(load_task(args.task), args.overrides);
  const std::uint64_t seed = args.seed.value_or(0);
  const std::string directory = args.out.empty() ? fmt::format("runs/{}-seed{}", task.config.name, seed) : args.out;
  const auto plant = make_plant(task);
  require_feasible_initial_states(task);  // valid already: every task load validates, make_plant checks dims
  const envs::TransitionDataset data = load_log(args.from_log, *plant);
  const auto lock = prepare_new_run(directory, task);

  const InterruptGuard interrupts;
  TrainingSession session(directory, task, seed, args.quiet, RunTimes{});
  const auto episodes = static_cast<int>(data.episode_ids().size());
  session.set_logged_data(args.from_log, episodes);
  session.note(fmt::format("training {} (seed {}) from {} ({} transitions, {} episodes) into {}", task.config.name,
                           seed, args.from_log, data.size(), episodes, directory));
  learn::OfflineOptions options;
  options.seed = seed;
  options.hooks = session.hooks();
  learn::RunResult result;
  try {
    result = learn::train_from_data(task.config, data, plant->observation_space().dim(), plant->action_space().dim(),
                                    options);
  } catch (const Interrupted&) {
    throw CliError(ExitCode::kInterrupted, "interrupted; an offline run has nothing to resume, start it again");
  } catch (const CliError&) {
    throw;  // from the session's hooks: an output failure (exit 7)
  } catch (const learn::InfeasibleInitialState& e) {
    stop_infeasible(session, task, e);
  } catch (const std::exception& error) {
    throw CliError(ExitCode::kTrainingFailed, std::string("training failed: ") + error.what());
  }
  session.finish(result);
}

void run(const TrainArgs& args) {
  if (!args.from_log.empty()) return run_from_log(args);
  std::unique_ptr<Resumed> resumed;
  std::unique_ptr<RunDirectoryLock> lock;
  TaskFile task;
  std::uint64_t seed = args.seed.value_or(0);
  std::string directory = args.out;
  if (args.resume) {
    if (directory.empty()) throw CliError(ExitCode::kUsage, "--resume needs --out DIR, the run directory to continue");
    if (!args.overrides.empty()) {
      throw CliError(ExitCode::kUsage, "--resume continues the run's own task (its task.toml); --set cannot change it");
    }
    task = load_run_task(directory);
    if (!args.task.empty()) {
      const std::string given = load_task(args.task).config.name;
      if (given != task.config.name) {
        throw CliError(ExitCode::kMismatch, directory + " holds a run of task '" + task.config.name + "', not '" +
                                                given + "'" + (given == args.task ? "" : " (" + args.task + ")"));
      }
    }
    lock = std::make_unique<RunDirectoryLock>(directory);
    resumed = std::make_unique<Resumed>(load_resumable(directory));
    // A mismatching seed is refused for a complete run too: the command asked for another run.
    if (args.seed && *args.seed != resumed->seed) {
      throw CliError(ExitCode::kMismatch,
                     fmt::format("{} was started with seed {}, not {}", directory, resumed->seed, *args.seed));
    }
    if (resumed->complete) {
      std::printf("%s: the run is already complete\n", directory.c_str());
      return;
    }
    // task.toml edited (or replaced) after the checkpoint was written.
    if (resumed->state.task_name != task.config.name) {
      throw CliError(ExitCode::kMismatch,
                     fmt::format("{}: the checkpoint is of task '{}', but {} is task '{}'",
                                 run_path(directory, run_file::kCheckpoint), resumed->state.task_name,
                                 run_path(directory, run_file::kTask), task.config.name));
    }
    seed = resumed->state.seed;
  } else {
    if (args.task.empty()) throw CliError(ExitCode::kUsage, "train needs a TASK (a task file or a built-in name)");
    task = override_task(load_task(args.task), args.overrides);
    if (directory.empty()) directory = fmt::format("runs/{}-seed{}", task.config.name, seed);
  }
  const auto plant = make_plant(task);
  require_feasible_initial_states(task);  // valid already: every task load validates, make_plant checks dims
  if (!args.resume) lock = prepare_new_run(directory, task);

  const InterruptGuard interrupts;
  TrainingSession session(directory, task, seed, args.quiet, resumed ? resumed->times : RunTimes{});
  session.note(
      fmt::format("{} {} (seed {}) into {}", resumed ? "resuming" : "training", task.config.name, seed, directory));
  learn::RunOptions options;
  options.seed = seed;
  options.hooks = session.hooks();
  options.resume = resumed ? &resumed->state : nullptr;
  learn::RunResult result;
  try {
    result = learn::train(task.config, *plant, options);
  } catch (const Interrupted&) {
    session.interrupted();
    throw CliError(ExitCode::kInterrupted, "interrupted; the run directory is resumable with --resume");
  } catch (const CliError&) {
    throw;  // from the session's hooks: an output failure (exit 7), the run directory stays resumable
  } catch (const envs::ExternalEnvError&) {
    throw;  // the environment's child failed (exit 12); resumable from the last checkpoint
  } catch (const learn::InfeasibleInitialState& e) {
    stop_infeasible(session, task, e);
  } catch (const std::exception& error) {
    throw CliError(ExitCode::kTrainingFailed, std::string("training failed: ") + error.what());
  }
  session.finish(result);
}

}  // namespace

void add_train_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("train", "Learn a policy for a task (PILCO, or SafePILCO with constraints)");
  auto args = std::make_shared<TrainArgs>();
  cmd->add_option("TASK", args->task, "Task file (.toml) or built-in task name (see `safepilco tasks`)");
  cmd->add_option("--seed", args->seed, "Seed of every random draw (default 0)")->check(seed_validator());
  cmd->add_option("--out", args->out, "Run directory (default runs/<task>-seed<seed>)");
  cmd->add_option("--from-log", args->from_log,
                  "Train from logged plant data (CSV, docs/environments-notes.md) instead of the simulator: one "
                  "model fit, policy optimisation and safety check");
  cmd->add_option("--set", args->overrides,
                  "Override one value of the task file, KEY=VALUE with a dotted key and a TOML value, e.g. "
                  "--set rollouts.N=2 (repeatable; the run's task.toml records the result)")
      ->allow_extra_args(false);
  cmd->add_flag("--resume", args->resume, "Continue the interrupted run in --out from its last completed iteration");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress output");
  cmd->callback([args] { run(*args); });
}

}  // namespace safepilco::cli
