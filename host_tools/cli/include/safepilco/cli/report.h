// `safepilco report`: runs grouped by task, the learning curve over seeds against the random-policy
// bands, the paper's Table-2 metrics for the constrained tasks, and wall times, as Markdown, JSON
// and one SVG per task. The metric definitions (the reference post-processing of
// ../shared/docs/environments.md sections 9 and 11, with the bugs of section 12 fixed) are listed
// in the report itself and in docs/reproduction.md. Mean +- std are over seeds, population std.
#ifndef SAFEPILCO_CLI_REPORT_H_
#define SAFEPILCO_CLI_REPORT_H_

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "safepilco/cli/learning_curve.h"
#include "safepilco/learn/trainer.h"

namespace safepilco::cli {

// One run directory as the report reads it: run.json, and data.csv for the BAS comfort metric.
struct ReportRun {
  std::string directory;  // as given
  std::string task;
  std::uint64_t seed = 0;
  std::string status;
  std::string env;
  bool safe = false;  // mode safe-pilco
  double epsilon = 0.0;
  int planned_iterations = 0;  // the task's N
  int random_steps = 0;        // environment steps of a random rollout (decisions x subs)
  int evaluation_steps = 0;    // of an evaluation rollout
  bool from_log = false;       // trained on logged data (--from-log): nothing ran on a system
  std::vector<learn::EpisodeLog> random_rollouts;
  // Read: iteration, verdict, rollout, evaluations, seconds and policy.seconds.
  std::vector<learn::IterationLog> iterations;
  double wall_time_s = 0.0;
  std::optional<double> cpu_time_s;  // none: the run did not record it (older runs)
  // BAS: RMS deviation of both zone temperatures from 20 C over the non-random rows of data.csv.
  std::optional<double> comfort_rms;
};

// Reads RUN_DIR/run.json (and data.csv for BAS); throws CliError(kInputFile) naming the directory
// without run.json, or the file and the field that is missing or malformed.
ReportRun read_report_run(const std::string& directory);

struct MeanStd {
  double mean = 0.0;
  double std = 0.0;  // population std
  int n = 0;
};

struct RunMetrics {
  const ReportRun* run = nullptr;
  std::vector<std::optional<double>> returns;      // per iteration: mean evaluation return (none: blocked)
  std::vector<std::optional<double>> best_so_far;  // per iteration: best of `returns` up to it
  std::optional<double> final_return, best_return, best_safe_return;
  int violation_episodes = 0;  // training rollouts with a violating step
  int violation_steps = 0;     // their violating steps
  int evaluation_violation_steps = 0;
  int random_violation_episodes = 0;
  int blocked_episodes = 0;
  int iterations = 0;
  int episodes = 0;  // on the system: random rollouts and training rollouts
  std::optional<double> seconds_per_iteration, policy_seconds_per_iteration;
};

struct IterationStats {
  int iteration = 0;
  std::optional<MeanStd> evaluation;   // over the runs whose policy ran at this iteration
  std::optional<MeanStd> best_so_far;  // over the runs with a return up to this iteration
  int blocked = 0;
  int violation_episodes = 0;
  std::optional<MeanStd> seconds;
};

struct BandInfo {
  std::string source;  // "published" (environments.md 11.1) or "own" (the runs' random rollouts)
  MeanStd returns;
  int steps = 0;  // environment steps per episode it was measured over
  bool drawn = false;
  std::string note;
};

struct TaskReport {
  std::string task, env;
  bool safe = false;
  bool best_so_far = false;  // the swimmer tasks (the paper's Figure 3)
  double epsilon = 0.0;
  int planned_iterations = 0;
  int evaluation_steps = 0;
  std::vector<RunMetrics> runs;  // sorted by seed
  std::vector<IterationStats> iterations;
  std::vector<BandInfo> bands;
  std::optional<MeanStd> violation_episodes, violation_steps, best_safe_return, blocked_episodes, iterations_run,
      comfort_rms, wall_time_s, cpu_time_s, seconds_per_iteration, policy_seconds_per_iteration, final_return,
      final_best_so_far;
};

// Groups by task (sorted by name) and computes every metric. `runs` must outlive the result. Two
// runs of one task with the same seed throw CliError(kMismatch).
std::vector<TaskReport> build_report(const std::vector<ReportRun>& runs);

std::string report_markdown(const std::vector<TaskReport>& report);
nlohmann::json report_json(const std::vector<TaskReport>& report);
LearningCurve report_curve(const TaskReport& task);
// The task's SVG file name: <task>.svg with any character outside [A-Za-z0-9._-] replaced.
std::string report_svg_name(const TaskReport& task);

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_REPORT_H_
