// The run directory `safepilco train` fills and `safepilco export` reads:
//   task.toml           the task file exactly as given (export and --resume read it back)
//   run.json            config, per-iteration metrics and timings, versions, and `summary`
//   data.csv            every transition, raw plant coordinates (episode,x*,u*,xn*)
//   learning-curve.svg  return per iteration against the random-policy band
//   rollout.svg         the last executed policy's predicted rollout (mean +- 2 std) against its
//                       episode, with the safe set's bounds (once a policy has run)
//   train.log           the progress lines, appended
//   checkpoint.json     the trainer's state after the last completed iteration (--resume)
//   policy.json         the final policy in device form (float32), the exporter's input
//   policy.blob         the certified blob (written when the predicted risk is within epsilon)
//   .lock               the lock of the one process writing the directory (RunDirectoryLock)
// Every file but the log is replaced atomically, so an interrupted run leaves complete files.
#ifndef SAFEPILCO_CLI_RUN_DIRECTORY_H_
#define SAFEPILCO_CLI_RUN_DIRECTORY_H_

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "safepilco/cli/learning_curve.h"
#include "safepilco/cli/task_file.h"
#include "safepilco/envs/dataset.h"
#include "safepilco/learn/trainer.h"

namespace safepilco::cli {

namespace run_file {
inline constexpr const char* kTask = "task.toml";
inline constexpr const char* kRun = "run.json";
inline constexpr const char* kData = "data.csv";
inline constexpr const char* kCurve = "learning-curve.svg";
inline constexpr const char* kRollout = "rollout.svg";
inline constexpr const char* kLog = "train.log";
inline constexpr const char* kCheckpoint = "checkpoint.json";
inline constexpr const char* kPolicy = "policy.json";
inline constexpr const char* kBlob = "policy.blob";
inline constexpr const char* kLock = ".lock";
}  // namespace run_file

std::string run_path(const std::string& directory, const char* file);

// One writer per run directory: an advisory lock (flock) on DIR/.lock, which holds the owner's
// PID, taken by train, train --resume and export before they write anything and held until the
// object is destroyed (or the process ends, however it ends). A second writer gets
// CliError(kOutput) naming the holder's PID; a directory that cannot hold the lock file too.
class RunDirectoryLock {
 public:
  explicit RunDirectoryLock(const std::string& directory);
  RunDirectoryLock(const RunDirectoryLock&) = delete;
  RunDirectoryLock& operator=(const RunDirectoryLock&) = delete;
  ~RunDirectoryLock();

 private:
  int fd_;
};

// Checks that `directory` may receive a new run: absent, empty, or a run directory (it holds
// task.toml or .lock); throws CliError(kOutput) for a directory with other files in it.
void check_new_run_directory(const std::string& directory);

// The task of an existing run (its task.toml); throws CliError(kInputFile) for a directory that
// holds no run.
TaskFile load_run_task(const std::string& directory);
// A JSON object from a file of the run; throws CliError(kInputFile) when it is missing, larger
// than input_limit::kRunFile, malformed or not an object.
nlohmann::json load_run_json(const std::string& directory, const char* file);

// Typed fields of a run file. Each throws CliError(kInputFile) "<where>: <key>: <problem>" for a
// missing field or a wrong type: a string; a finite number in [lo, hi]; a seed, an integer in
// 0 .. 2^64-1 written as one (never -1, 1.5 or 2^64 turned into another seed).
std::string string_field(const nlohmann::json& object, const std::string& key, const std::string& where);
double number_field(const nlohmann::json& object, const std::string& key, const std::string& where, double lo,
                    double hi);
std::uint64_t seed_field(const nlohmann::json& object, const std::string& key, const std::string& where);

// The time a run has taken so far over all its sessions (a resumed run adds its parts): wall
// clock, and the CPU time of the process, every thread, user + system (unknown for a run resumed
// from a run.json written before cpu_time_s was recorded). On a shared machine the CPU time is the
// honest cost; the wall time depends on what else ran.
struct RunTimes {
  double wall_s = 0.0;
  std::optional<double> cpu_s = 0.0;
};

// The `summary` object of run.json (final_return, best_return, best_safe_return, violations,
// blocked_episodes, episodes, predicted_risk, wall_time_s, cpu_time_s (null: unknown), seconds).
nlohmann::json run_summary(const learn::TrainingState& state, double predicted_risk, const RunTimes& times);

// Mean and population std (divide by n) of the values; none for no values.
std::optional<std::pair<double, double>> mean_and_std(const std::vector<double>& values);

// The return of an iteration: mean and population std of its evaluation returns (the rollout's
// return when it has none); none when no policy ran.
std::optional<std::pair<double, double>> iteration_return(const learn::IterationLog& log);

// Whether every episode of the iteration that ran on the system (the training rollout and the
// evaluation rollouts) stayed in the safe set; summary.best_safe_return takes only these.
bool iteration_respects_constraints(const learn::IterationLog& log);

// The learning curve of a (possibly partial) run.
LearningCurve learning_curve(const learn::TrainingState& state, const std::string& title);

// A transition CSV (a run's data.csv, a --from-log plant log), read like every input file
// (regular file, size cap); throws CliError(kInputFile) naming the file, line and column.
envs::TransitionDataset read_transitions_file(const std::string& path, const std::string& what);

// The trainer's data (planning coordinates) back in raw plant coordinates.
envs::TransitionDataset raw_transitions(const learn::TrainingState& state);

// The parsed task as JSON (run.json "config").
nlohmann::json task_config_json(const TaskFile& task);

// Versions of everything that shapes a run's numbers.
nlohmann::json build_versions();

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_RUN_DIRECTORY_H_
