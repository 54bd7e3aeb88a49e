// One `safepilco train` invocation on a run directory: turns the trainer's hooks into the
// progress display, the log, and the atomically replaced run files; exports the final policy.
#ifndef SAFEPILCO_CLI_TRAINING_SESSION_H_
#define SAFEPILCO_CLI_TRAINING_SESSION_H_

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "safepilco/cli/progress.h"
#include "safepilco/cli/run_directory.h"
#include "safepilco/cli/task_file.h"
#include "safepilco/learn/trainer.h"

namespace safepilco::cli {

class TrainingSession {
 public:
  // `previous_wall_s`: the wall time of the interrupted run this one resumes (0 for a new run).
  // previous: the time of the run's earlier sessions (zero for a new run).
  TrainingSession(std::string directory, TaskFile task, std::uint64_t seed, bool quiet, RunTimes previous);
  TrainingSession(const TrainingSession&) = delete;
  TrainingSession& operator=(const TrainingSession&) = delete;
  ~TrainingSession();

  learn::Hooks hooks();
  // A run on logged data (--from-log): run.json records the file, and its summary counts the
  // logged episodes (the run itself executes none).
  void set_logged_data(std::string file, int episodes);
  // A permanent line on the display and in train.log.
  void note(const std::string& text);
  // Writes policy.json, policy.blob (when certified), the final run.json and plot.
  void finish(const learn::RunResult& result);
  // Records the interruption in run.json (status "interrupted").
  void interrupted();
  // Records an infeasible task in run.json (status "infeasible", `stop_reason`) and the log.
  void infeasible(const std::string& message);

 private:
  void on_progress(const learn::Progress& progress);
  void on_checkpoint(const learn::TrainingState& state);
  void write_run_files(const learn::TrainingState& state, const std::string& status, double predicted_risk);
  RunTimes run_times() const;

  std::string directory_;
  TaskFile task_;
  std::uint64_t seed_;
  Progress progress_;
  std::FILE* log_ = nullptr;
  std::chrono::steady_clock::time_point start_;
  double start_cpu_s_;
  RunTimes previous_;
  std::size_t iterations_reported_ = 0;
  bool hinted_inducing_points_ = false;  // the hint is said once per run
  std::unique_ptr<learn::TrainingState> last_state_;
  std::string logged_data_file_;  // empty: the simulator
  int logged_episodes_ = 0;
  std::string stop_reason_;  // why the run stopped early (run.json); empty: it did not
};

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_TRAINING_SESSION_H_
