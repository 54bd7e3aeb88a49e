#include "safepilco/cli/run_directory.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <sstream>

#include "safepilco/blob_layout.h"
#include "safepilco/cli/atomic_file.h"
#include "safepilco/cli/blob_description.h"
#include "safepilco/cli/exit_code.h"
#include "safepilco/core/gp_factorisation.h"
#include "safepilco/core/moment_matching.h"
#include "safepilco/envs/csv.h"

namespace safepilco::cli {
namespace {

using nlohmann::json;

bool blocked(const learn::IterationLog& log) { return log.verdict == learn::IterationVerdict::kBlocked; }

// The episodes that ran on the system in an iteration: the training rollout and the evaluations.
std::vector<const learn::EpisodeLog*> episodes_of(const learn::IterationLog& log) {
  std::vector<const learn::EpisodeLog*> episodes;
  if (log.rollout) episodes.push_back(&*log.rollout);
  for (const learn::EpisodeLog& e : log.evaluations) episodes.push_back(&e);
  return episodes;
}

json optional_number(const std::optional<double>& value) { return value ? json(*value) : json(nullptr); }

Eigen::VectorXd to_raw(const Eigen::VectorXd& x, const learn::TrainingState& state) {
  if (state.norm_mean.size() == 0) return x;
  return (x.array() * state.norm_std.array() + state.norm_mean.array()).matrix();
}

json reward_json(const learn::RewardSpec& reward) {
  static const char* const kinds[] = {"exponential", "linear", "combined"};
  json j = {{"kind", kinds[static_cast<int>(reward.kind)]}};
  if (reward.target.size() > 0)
    j["target"] = std::vector<double>(reward.target.data(), reward.target.data() + reward.target.size());
  if (reward.weights.size() > 0) {
    j["weights"] = std::vector<double>(reward.weights.data(), reward.weights.data() + reward.weights.size());
    j["scales"] = reward.weights_normalised ? "normalised" : "raw";
  }
  for (std::size_t i = 0; i < reward.parts.size(); ++i) {
    json part = reward_json(reward.parts[i]);
    part["coefficient"] = reward.coefficients[i];
    j["parts"].push_back(part);
  }
  return j;
}

std::vector<double> to_vector(const Eigen::MatrixXd& m) { return {m.data(), m.data() + m.size()}; }

}  // namespace

std::optional<std::pair<double, double>> mean_and_std(const std::vector<double>& values) {
  if (values.empty()) return std::nullopt;
  const auto n = static_cast<double>(values.size());
  double mean = 0.0, squares = 0.0;
  for (const double v : values) mean += v / n;
  for (const double v : values) squares += (v - mean) * (v - mean);
  return std::make_pair(mean, std::sqrt(squares / n));
}

std::optional<std::pair<double, double>> iteration_return(const learn::IterationLog& log) {
  std::vector<double> returns;
  for (const learn::EpisodeLog& e : log.evaluations) returns.push_back(e.return_full);
  if (returns.empty() && log.rollout) returns.push_back(log.rollout->return_full);
  return mean_and_std(returns);
}

bool iteration_respects_constraints(const learn::IterationLog& log) {
  const auto episodes = episodes_of(log);
  return std::all_of(episodes.begin(), episodes.end(),
                     [](const learn::EpisodeLog* e) { return e->violation_steps == 0; });
}

std::string run_path(const std::string& directory, const char* file) {
  return (std::filesystem::path(directory) / file).string();
}

RunDirectoryLock::RunDirectoryLock(const std::string& directory) {
  const std::string path = run_path(directory, run_file::kLock);
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw CliError(ExitCode::kOutput, path + ": cannot create the run directory's lock: " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    char holder[32] = {};
    const ssize_t got = ::pread(fd_, holder, sizeof holder - 1, 0);
    ::close(fd_);
    if (error != EWOULDBLOCK) throw CliError(ExitCode::kOutput, path + ": cannot lock: " + std::strerror(error));
    const std::string pid =
        got > 0 ? std::string(holder, static_cast<std::size_t>(got)) : std::string("not yet recorded");
    throw CliError(ExitCode::kOutput, directory + ": in use by another safepilco process (PID " + pid + ", holding " +
                                          path + "); wait for it to finish");
  }
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    const int error = errno;
    ::close(fd_);
    throw CliError(ExitCode::kOutput, path + ": cannot write the lock: " + std::strerror(error));
  }
}

RunDirectoryLock::~RunDirectoryLock() { ::close(fd_); }

void check_new_run_directory(const std::string& directory) {
  std::error_code error;
  if (!std::filesystem::is_directory(directory, error)) return;  // created later, or refused as not a directory
  if (std::filesystem::exists(run_path(directory, run_file::kTask)) ||
      std::filesystem::exists(run_path(directory, run_file::kLock))) {
    return;
  }
  if (std::filesystem::directory_iterator(directory, error) != std::filesystem::directory_iterator()) {
    throw CliError(ExitCode::kOutput, directory + ": not empty and not a run directory; choose a new or empty --out");
  }
}

TaskFile load_run_task(const std::string& directory) {
  const std::string path = run_path(directory, run_file::kTask);
  if (!std::filesystem::exists(path)) {
    throw CliError(ExitCode::kInputFile, directory + ": not a run directory (no " + run_file::kTask + ")");
  }
  return parse_task_file(read_file_bytes(path, "task file", input_limit::kTaskFile), path);
}

json load_run_json(const std::string& directory, const char* file) {
  const std::string path = run_path(directory, file);
  const std::string text = read_file_bytes(path, file, input_limit::kRunFile);
  json parsed;
  try {
    parsed = json::parse(text);
  } catch (const json::parse_error& error) {
    throw CliError(ExitCode::kInputFile, path + ": malformed JSON: " + error.what());
  }
  if (!parsed.is_object())
    throw CliError(ExitCode::kInputFile, path + ": expected a JSON object, got " + parsed.type_name());
  return parsed;
}

namespace {

const json& field(const json& object, const std::string& key, const std::string& where) {
  if (!object.is_object() || !object.contains(key))
    throw CliError(ExitCode::kInputFile, where + ": " + key + ": missing");
  return object[key];
}

[[noreturn]] void bad_field(const std::string& key, const std::string& where, const std::string& problem) {
  throw CliError(ExitCode::kInputFile, where + ": " + key + ": " + problem);
}

}  // namespace

std::string string_field(const json& object, const std::string& key, const std::string& where) {
  const json& value = field(object, key, where);
  if (!value.is_string()) bad_field(key, where, std::string("expected a string, got ") + value.type_name());
  return value.get<std::string>();
}

double number_field(const json& object, const std::string& key, const std::string& where, double lo, double hi) {
  const json& value = field(object, key, where);
  if (!value.is_number()) bad_field(key, where, std::string("expected a number, got ") + value.type_name());
  const double number = value.get<double>();
  if (!(number >= lo && number <= hi)) bad_field(key, where, fmt::format("{} outside [{}, {}]", value.dump(), lo, hi));
  return number;
}

std::uint64_t seed_field(const json& object, const std::string& key, const std::string& where) {
  const json& value = field(object, key, where);
  if (!value.is_number_unsigned()) {
    bad_field(key, where, "expected an integer in 0 .. 18446744073709551615, got " + value.dump());
  }
  return value.get<std::uint64_t>();
}

json run_summary(const learn::TrainingState& state, double predicted_risk, const RunTimes& times) {
  std::optional<double> final_return, best_return, best_safe_return;
  int executed = 0;
  double fit_s = 0, optimise_s = 0, rollouts_s = 0, evaluation_s = 0;
  for (const learn::IterationLog& log : state.log) {
    if (log.rollout) ++executed;
    fit_s += log.model.seconds;
    optimise_s += log.policy.seconds;
    rollouts_s += log.rollout_seconds;
    evaluation_s += log.evaluation_seconds;
    const auto result = iteration_return(log);
    if (blocked(log) || !result) continue;
    final_return = result->first;
    best_return = std::max(best_return.value_or(-HUGE_VAL), result->first);
    if (iteration_respects_constraints(log))
      best_safe_return = std::max(best_safe_return.value_or(-HUGE_VAL), result->first);
  }
  return {{"final_return", optional_number(final_return)},
          {"best_return", optional_number(best_return)},
          {"best_safe_return", optional_number(best_safe_return)},
          {"violations", state.violation_episodes},
          {"violation_steps", state.violation_steps},
          {"blocked_episodes", state.blocked_episodes},
          {"episodes", static_cast<int>(state.random_rollouts.size()) + executed},
          {"iterations", state.iterations_done},
          {"predicted_risk", predicted_risk},
          {"wall_time_s", times.wall_s},
          {"cpu_time_s", optional_number(times.cpu_s)},
          {"seconds",
           {{"model_fit", fit_s},
            {"policy_optimisation", optimise_s},
            {"rollouts", rollouts_s},
            {"evaluation", evaluation_s}}}};
}

LearningCurve learning_curve(const learn::TrainingState& state, const std::string& title) {
  LearningCurve curve;
  curve.title = title;
  std::vector<double> random_returns;
  for (const learn::EpisodeLog& e : state.random_rollouts) random_returns.push_back(e.return_full);
  if (const auto random = mean_and_std(random_returns)) {
    curve.bands.push_back({"random policy (mean ± std)", random->first, random->second});
  }
  for (const learn::IterationLog& log : state.log) {
    CurvePoint point;
    point.iteration = log.iteration;
    point.blocked = blocked(log);
    if (const auto result = iteration_return(log); result && !point.blocked) {
      point.mean_return = result->first;
      point.std_return = result->second;
    }
    for (const learn::EpisodeLog* e : episodes_of(log)) point.violations += e->violation_steps > 0 ? 1 : 0;
    curve.points.push_back(point);
  }
  return curve;
}

envs::TransitionDataset read_transitions_file(const std::string& path, const std::string& what) {
  std::istringstream text(read_file_bytes(path, what, input_limit::kCsvLog));
  try {
    return envs::parse_transitions_csv(text, path);
  } catch (const envs::DataError& error) {
    throw CliError(ExitCode::kInputFile, error.what());
  }
}

envs::TransitionDataset raw_transitions(const learn::TrainingState& state) {
  envs::TransitionDataset raw(state.data.state_dim(), state.data.action_dim());
  for (const envs::Transition& t : state.data.transitions()) {
    raw.add(t.episode, to_raw(t.x, state), t.u, to_raw(t.x_next, state));
  }
  return raw;
}

json task_config_json(const TaskFile& task) {
  const learn::TaskConfig& c = task.config;
  json j = {{"source", task.source},
            {"name", c.name},
            {"env", c.env},
            {"env_params", task.env_options.params},
            {"state_dim", task.state_dim},
            {"action_dim", task.action_dim},
            {"mode", c.mode == learn::Mode::kSafePilco ? "safe-pilco" : "pilco"},
            {"J", c.J},
            {"N", c.N},
            {"subs", c.subs},
            {"horizon", c.horizon},
            {"rollout_length", c.rollout_length},
            {"random_rollout_length", c.random_rollout_length},
            {"data_kept_per_rollout", c.data_kept_per_rollout},
            {"controller", c.controller == learn::ControllerKind::kRbf ? "rbf" : "linear"},
            {"basis_functions", c.basis_functions},
            {"max_action", to_vector(c.max_action)},
            {"m_init", to_vector(c.m_init)},
            {"S_init", to_vector(c.S_init)},
            {"initial_state_scales", c.initial_cov_normalised ? "normalised" : "raw"},
            {"reward", reward_json(c.reward)},
            {"constraints", safe_set_json(c.constraints)},
            {"constraints_text", format_safe_set(c.constraints)},
            {"epsilon", c.epsilon},
            {"xi0", c.xi0},
            {"policy_maxiter", c.policy_maxiter},
            {"policy_restarts", c.policy_restarts},
            {"policy_start", c.policy_start == learn::PolicyStart::kBestExecuted ? "best" : "last"},
            {"model_maxiter", c.model_maxiter},
            {"model_restarts", c.model_restarts},
            {"fixed_noise", c.fixed_noise ? json(*c.fixed_noise) : json(nullptr)},
            {"inducing_points", c.inducing_points},
            {"normalise_states", c.normalise_states},
            {"predict_with_noise", c.predict_with_noise},
            {"eval_runs", c.eval_runs},
            {"eval_length", c.eval_length},
            {"toml", task.text}};
  return j;
}

json build_versions() {
  return {{"safepilco", SAFEPILCO_VERSION},
          {"blob_format", fmt::format("{}.{}", blob::kFormatMajor, blob::kFormatMinor)},
          {"eigen", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
          {"compiler", __VERSION__},
          {"vector_instruction_set", core::moment_matching_instruction_set()},
          {"dense_instruction_set", core::dense_instruction_set()}};
}

}  // namespace safepilco::cli
