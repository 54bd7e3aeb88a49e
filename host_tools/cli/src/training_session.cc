#include "training_session.h"

#include <sys/resource.h>

#include <cmath>
#include <ctime>
#include <fmt/format.h>
#include <sstream>

#include "interrupt.h"
#include "safepilco/cli/atomic_file.h"
#include "safepilco/cli/exit_code.h"
#include "safepilco/cli/exporter.h"
#include "safepilco/cli/inducing_points_hint.h"
#include "safepilco/cli/learning_curve.h"
#include "safepilco/cli/rollout_plot.h"
#include "safepilco/cli/run_directory.h"
#include "safepilco/envs/csv.h"
#include "safepilco/learn/json.h"

namespace safepilco::cli {
namespace {

using nlohmann::json;

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

// `offline`: a --from-log run, whose steps are attempts at a policy the check accepts.
std::string status_text(const learn::Progress& p, const learn::TaskConfig& task, bool offline) {
  const std::string iteration = fmt::format("{} {}/{}", offline ? "attempt" : "iteration", p.iteration, p.iterations);
  switch (p.phase) {
    case learn::Phase::kRandomRollouts: return fmt::format("random rollouts: episode {}/{}", p.episode + 1, task.J);
    case learn::Phase::kModelFit: return iteration + ": fitting the GP dynamics model";
    case learn::Phase::kPolicyOptimisation:
      return fmt::format("{}: policy optimisation, run {}/{}, evaluation {}, best objective {:.5g}", iteration,
                         p.optimiser_run + 1, task.policy_restarts, p.evaluation, p.objective);
    case learn::Phase::kSafetyCheck: return iteration + ": safety check";
    case learn::Phase::kRollout: return iteration + ": rollout on the system";
    case learn::Phase::kEvaluation:
      return fmt::format("{}: evaluation rollout {}/{}", iteration, p.episode + 1, task.eval_runs);
    case learn::Phase::kDone: return "done";
  }
  return iteration;
}

std::string mean_std(const std::vector<learn::EpisodeLog>& episodes) {
  if (episodes.empty()) return "-";
  double mean = 0.0, squares = 0.0;
  const auto n = static_cast<double>(episodes.size());
  for (const learn::EpisodeLog& e : episodes) mean += e.return_full / n;
  for (const learn::EpisodeLog& e : episodes) squares += (e.return_full - mean) * (e.return_full - mean);
  return fmt::format("{:.4g} +- {:.3g}", mean, std::sqrt(squares / n));
}

std::string iteration_line(const learn::IterationLog& log, const learn::TaskConfig& task) {
  std::string line = fmt::format("iteration {}/{} {}", log.iteration, task.N, learn::to_string(log.verdict));
  if (task.mode == learn::Mode::kSafePilco) {
    line += fmt::format(": risk {:.4g} (epsilon {:.3g}), xi {:.4g} -> {:.4g}", log.predicted_risk, task.epsilon, log.xi,
                        log.next_xi);
  }
  line += fmt::format(", predicted return {:.4g}", log.predicted_return);
  if (log.rollout) {
    line += fmt::format(", rollout return {:.4g}", log.rollout->return_full);
    if (log.rollout->violation_steps > 0) line += fmt::format(" ({} violating steps)", log.rollout->violation_steps);
  }
  if (!log.evaluations.empty()) {
    line += fmt::format(", evaluation {} over {}", mean_std(log.evaluations), log.evaluations.size());
  }
  return line + fmt::format(", {:.1f} s", log.seconds);
}

// CPU time of this process so far, every thread, user + system.
double process_cpu_s() {
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

}  // namespace

TrainingSession::TrainingSession(std::string directory, TaskFile task, std::uint64_t seed, bool quiet,
                                 RunTimes previous)
    : directory_(std::move(directory)),
      task_(std::move(task)),
      seed_(seed),
      progress_(Progress::for_stream(stderr, quiet)),
      start_(std::chrono::steady_clock::now()),
      start_cpu_s_(process_cpu_s()),
      previous_(previous) {
  const std::string log_path = run_path(directory_, run_file::kLog);
  log_ = std::fopen(log_path.c_str(), "a");
  if (log_ == nullptr) throw CliError(ExitCode::kOutput, log_path + ": cannot open the log for writing");
}

TrainingSession::~TrainingSession() {
  progress_.finish();
  std::fclose(log_);
}

learn::Hooks TrainingSession::hooks() {
  learn::Hooks hooks;
  hooks.on_progress = [this](const learn::Progress& p) { on_progress(p); };
  hooks.on_checkpoint = [this](const learn::TrainingState& s) { on_checkpoint(s); };
  return hooks;
}

void TrainingSession::set_logged_data(std::string file, int episodes) {
  logged_data_file_ = std::move(file);
  logged_episodes_ = episodes;
}

void TrainingSession::note(const std::string& text) {
  progress_.line(text);
  std::fprintf(log_, "%s %s\n", utc_now().c_str(), text.c_str());
  std::fflush(log_);
}

RunTimes TrainingSession::run_times() const {
  RunTimes times;
  times.wall_s = previous_.wall_s + std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  times.cpu_s =
      previous_.cpu_s ? std::optional<double>(*previous_.cpu_s + process_cpu_s() - start_cpu_s_) : std::nullopt;
  return times;
}

void TrainingSession::on_progress(const learn::Progress& progress) {
  InterruptGuard::check();
  progress_.update(status_text(progress, task_.config, !logged_data_file_.empty()));
}

void TrainingSession::on_checkpoint(const learn::TrainingState& state) {
  if (state.log.empty() && iterations_reported_ == 0) {
    note(fmt::format("random rollouts: {} episodes, return {}", state.random_rollouts.size(),
                     mean_std(state.random_rollouts)));
  }
  for (; iterations_reported_ < state.log.size(); ++iterations_reported_) {
    const learn::IterationLog& log = state.log[iterations_reported_];
    note(iteration_line(log, task_.config));
    const double per_evaluation = log.policy.evaluations > 0 ? log.policy.seconds / log.policy.evaluations : 0.0;
    if (const auto hint = inducing_points_hint(log.model.data_points, task_.config.inducing_points, per_evaluation);
        hint && !hinted_inducing_points_) {
      note(*hint);
      hinted_inducing_points_ = true;
    }
  }
  write_file_atomically(run_path(directory_, run_file::kCheckpoint), learn::to_json(state).dump() + "\n");
  write_run_files(state, "running", state.log.empty() ? 1.0 : state.log.back().predicted_risk);
  last_state_ = std::make_unique<learn::TrainingState>(state);
}

void TrainingSession::write_run_files(const learn::TrainingState& state, const std::string& status,
                                      double predicted_risk) {
  std::ostringstream csv;
  envs::write_transitions_csv(csv, raw_transitions(state));
  write_file_atomically(run_path(directory_, run_file::kData), csv.str());
  const std::string title = fmt::format("{} (seed {}): return per iteration", task_.config.name, seed_);
  write_file_atomically(run_path(directory_, run_file::kCurve),
                        render_learning_curve_svg(learning_curve(state, title)));
  if (state.planned_rollout) {
    const std::string rollout_title = fmt::format("{} (seed {}): planned against executed rollout, iteration {}",
                                                  task_.config.name, seed_, state.planned_rollout->iteration);
    write_file_atomically(run_path(directory_, run_file::kRollout),
                          render_rollout_svg(*state.planned_rollout, task_.config.constraints, rollout_title));
  }
  json random_rollouts = json::array();
  for (const learn::EpisodeLog& e : state.random_rollouts) random_rollouts.push_back(learn::to_json(e));
  json run = {{"format", 1},
              {"status", status},
              {"updated_at", utc_now()},
              {"task", task_.config.name},
              {"seed", seed_},
              {"versions", build_versions()},
              {"config", task_config_json(task_)},
              {"random_rollouts", random_rollouts},
              {"iterations", learn::log_to_json(state.log)},
              {"summary", run_summary(state, predicted_risk, run_times())}};
  if (!stop_reason_.empty()) run["stop_reason"] = stop_reason_;
  if (!logged_data_file_.empty()) {
    run["data_source"] = {{"from_log", logged_data_file_}, {"episodes", logged_episodes_}};
    run["summary"]["episodes"] = logged_episodes_;
  }
  write_file_atomically(run_path(directory_, run_file::kRun), run.dump(2) + "\n");
}

void TrainingSession::interrupted() {
  progress_.finish();
  if (last_state_) {
    write_run_files(*last_state_, "interrupted",
                    last_state_->log.empty() ? 1.0 : last_state_->log.back().predicted_risk);
  }
  note(fmt::format("interrupted after {} completed iterations; continue with: safepilco train --resume --out {}",
                   last_state_ ? last_state_->iterations_done : 0, directory_));
}

void TrainingSession::infeasible(const std::string& message) {
  progress_.finish();
  stop_reason_ = message;
  if (last_state_) write_run_files(*last_state_, "infeasible", 1.0);
  note(message);
}

void TrainingSession::finish(const learn::RunResult& result) {
  const learn::ExportedPolicy policy = result.policy->export_policy(result.norm_mean, result.norm_std);
  const json policy_file = {{"policy", exported_policy_json(policy)},
                            {"predicted_risk", result.predicted_risk},
                            {"policy_was_executed", result.policy_was_executed}};
  write_file_atomically(run_path(directory_, run_file::kPolicy), policy_file.dump(2) + "\n");
  write_run_files(result.state, "complete", result.predicted_risk);
  ExportRequest request;
  request.policy = &policy;
  request.task = &task_;
  request.seed = seed_;
  request.predicted_risk = result.predicted_risk;
  try {
    write_file_atomically(run_path(directory_, run_file::kBlob), [&] {
      const std::vector<std::uint8_t> bytes = build_blob(request);
      return std::string(bytes.begin(), bytes.end());
    }());
    note(fmt::format("{}: certified policy (predicted risk {:.4g} < epsilon {:.3g})",
                     run_path(directory_, run_file::kBlob), result.predicted_risk, task_.config.epsilon));
  } catch (const CliError& error) {
    if (error.code() != ExitCode::kRiskAboveEpsilon) throw;
    note(
        fmt::format("no policy.blob: predicted risk {:.4g} is not below epsilon {:.3g}; `safepilco export --force {}` "
                    "exports it anyway",
                    result.predicted_risk, task_.config.epsilon, directory_));
  }
  const json summary = run_summary(result.state, result.predicted_risk, run_times());
  const int steps = result.state.iterations_done;
  const std::string done = logged_data_file_.empty()
                               ? fmt::format("{} iterations", steps)
                               : fmt::format("{} attempt{} on logged data", steps, steps == 1 ? "" : "s");
  const json& seconds = summary["seconds"];
  note(fmt::format(
      "done: {}, final return {}, best safe return {}, {} violating and {} blocked episodes, {:.1f} s "
      "(CPU {}; model fit {:.1f} s, policy optimisation {:.1f} s, rollouts {:.1f} s, evaluation {:.1f} s)",
      done, summary["final_return"].dump(), summary["best_safe_return"].dump(), summary["violations"].get<int>(),
      summary["blocked_episodes"].get<int>(), summary["wall_time_s"].get<double>(),
      summary["cpu_time_s"].is_number() ? fmt::format("{:.1f} s", summary["cpu_time_s"].get<double>()) : "unknown",
      seconds["model_fit"].get<double>(), seconds["policy_optimisation"].get<double>(),
      seconds["rollouts"].get<double>(), seconds["evaluation"].get<double>()));
}

}  // namespace safepilco::cli
