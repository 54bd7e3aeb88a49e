#include "safepilco/learn/json.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace safepilco::learn {
namespace {

using nlohmann::json;

json vector_json(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

// Row-major nested arrays.
json matrix_json(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) rows.push_back(vector_json(m.row(r).transpose()));
  return json{{"rows", m.rows()}, {"cols", m.cols()}, {"data", rows}};
}

const json& at(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key))
    throw std::invalid_argument(std::string("checkpoint: missing key '") + key + "'");
  return j.at(key);
}

[[noreturn]] void bad_value(const char* key, const std::string& what) {
  throw std::invalid_argument(std::string("checkpoint: key '") + key + "': " + what);
}

// An integer of T's range written as an integer: JSON's -1, 1.5 or 2^64 never become another T.
template <typename T>
void check_integer(const json& v, const char* key) {
  if (!v.is_number_integer())
    bad_value(key, std::string("expected an integer, got ") + (v.is_number() ? "a fraction" : v.type_name()));
  const auto max = static_cast<std::uint64_t>(std::numeric_limits<T>::max());
  bool fits = false;
  if (v.is_number_unsigned()) {
    fits = v.get<std::uint64_t>() <= max;
  } else {
    const auto value = v.get<std::int64_t>();
    fits = value >= 0 ? static_cast<std::uint64_t>(value) <= max
                      : std::is_signed_v<T> && value >= static_cast<std::int64_t>(std::numeric_limits<T>::min());
  }
  if (!fits) bad_value(key, "integer " + v.dump() + " out of range");
}

template <typename T>
T get(const json& j, const char* key) {
  const json& v = at(j, key);
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) check_integer<T>(v, key);
  try {
    return v.get<T>();
  } catch (const json::exception& e) {
    bad_value(key, e.what());
  }
}

Eigen::VectorXd vector_from(const json& j, const char* key) {
  const std::vector<double> v = get<std::vector<double>>(j, key);
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// A number, or null for one that is not (NaN).
double number_from(const json& j, const char* key) {
  const json& v = at(j, key);
  return v.is_null() ? std::nan("") : get<double>(j, key);
}

Eigen::MatrixXd matrix_from(const json& j, const char* key) {
  const json& m = at(j, key);
  const auto rows = get<Eigen::Index>(m, "rows"), cols = get<Eigen::Index>(m, "cols");
  const json& data = at(m, "data");
  if (rows < 0 || cols < 0 || !data.is_array() || static_cast<Eigen::Index>(data.size()) != rows)
    throw std::invalid_argument(std::string("checkpoint: matrix '") + key + "' is malformed");
  Eigen::MatrixXd out(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const std::vector<double> row = data[static_cast<std::size_t>(r)].get<std::vector<double>>();
    if (static_cast<Eigen::Index>(row.size()) != cols)
      throw std::invalid_argument(std::string("checkpoint: matrix '") + key + "' has a short row");
    for (Eigen::Index c = 0; c < cols; ++c) out(r, c) = row[static_cast<std::size_t>(c)];
  }
  return out;
}

EpisodeLog episode_from(const json& j) {
  EpisodeLog e;
  e.return_full = get<double>(j, "return");
  e.steps = get<int>(j, "steps");
  e.violation_steps = get<int>(j, "violation_steps");
  e.terminated = get<bool>(j, "terminated");
  return e;
}

ModelFitLog model_from(const json& j) {
  ModelFitLog m;
  m.refitted = get<bool>(j, "refitted");
  m.data_points = get<int>(j, "data_points");
  m.nlml = get<std::vector<double>>(j, "nlml");
  m.noise_std = get<std::vector<double>>(j, "noise_std");
  m.signal_std = get<std::vector<double>>(j, "signal_std");
  m.jitter = get<std::vector<double>>(j, "jitter");
  m.cholesky_failures = get<int>(j, "cholesky_failures");
  m.new_data_rmse = get<std::vector<double>>(j, "new_data_rmse");
  m.seconds = get<double>(j, "seconds");
  return m;
}

PolicyOptimisationLog policy_from(const json& j) {
  PolicyOptimisationLog p;
  p.runs = get<int>(j, "runs");
  p.evaluations = get<int>(j, "evaluations");
  p.failed_evaluations = get<int>(j, "failed_evaluations");
  p.best_run = get<int>(j, "best_run");
  p.budget_exhausted = get<bool>(j, "budget_exhausted");
  // Absent in checkpoints written before the certified fallback existed.
  p.certified_fallback = j.contains("certified_fallback") && get<bool>(j, "certified_fallback");
  p.best_objective = get<double>(j, "best_objective");
  // Absent in logs written before policy_optimiser.start existed: from the last policy.
  p.start = j.contains("start") ? get<int>(j, "start") : -1;
  p.start_objective = j.contains("start_objective") ? number_from(j, "start_objective") : std::nan("");
  p.failures = get<std::vector<std::string>>(j, "failures");
  p.seconds = get<double>(j, "seconds");
  return p;
}

// NaN (an unknown predicted risk) is not JSON: written as null, read back as NaN.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
// A predicted risk: a probability in [0, 1], or unknown (NaN).
double risk_from(const json& j, const char* key) {
  const double risk = number_from(j, key);
  if (risk < 0.0 || risk > 1.0) bad_value(key, "risk " + at(j, key).dump() + " outside [0, 1]");
  return risk;
}

IterationLog iteration_from(const json& j) {
  IterationLog l;
  l.iteration = get<int>(j, "iteration");
  const std::string verdict = get<std::string>(j, "verdict");
  const std::optional<IterationVerdict> parsed = parse_iteration_verdict(verdict);
  if (!parsed) {
    bad_value("verdict", "'" + verdict + "' is not executed, accepted, accepted_relaxed or blocked");
  }
  l.verdict = *parsed;
  l.xi = get<double>(j, "xi");
  l.next_xi = get<double>(j, "next_xi");
  l.predicted_return = number_from(j, "predicted_return");
  l.predicted_risk = risk_from(j, "predicted_risk");
  l.predicted_risk_error = get<double>(j, "predicted_risk_error");
  l.model = model_from(at(j, "model"));
  l.policy = policy_from(at(j, "policy"));
  if (!at(j, "rollout").is_null()) l.rollout = episode_from(at(j, "rollout"));
  for (const json& e : at(j, "evaluations")) l.evaluations.push_back(episode_from(e));
  l.evaluation_mean_return = get<double>(j, "evaluation_mean_return");
  l.rollout_seconds = get<double>(j, "rollout_seconds");
  l.evaluation_seconds = get<double>(j, "evaluation_seconds");
  l.seconds = get<double>(j, "seconds");
  return l;
}

}  // namespace

json to_json(const ModelFitLog& m) {
  return {{"refitted", m.refitted},
          {"data_points", m.data_points},
          {"nlml", m.nlml},
          {"noise_std", m.noise_std},
          {"signal_std", m.signal_std},
          {"jitter", m.jitter},
          {"cholesky_failures", m.cholesky_failures},
          {"new_data_rmse", m.new_data_rmse},
          {"seconds", m.seconds}};
}

json to_json(const PolicyOptimisationLog& p) {
  return {{"runs", p.runs},
          {"evaluations", p.evaluations},
          {"failed_evaluations", p.failed_evaluations},
          {"best_run", p.best_run},
          {"budget_exhausted", p.budget_exhausted},
          {"certified_fallback", p.certified_fallback},
          {"best_objective", number(p.best_objective)},
          {"start", p.start},
          {"start_objective", number(p.start_objective)},
          {"failures", p.failures},
          {"seconds", p.seconds}};
}

json to_json(const EpisodeLog& e) {
  return {{"return", e.return_full},
          {"steps", e.steps},
          {"violation_steps", e.violation_steps},
          {"terminated", e.terminated}};
}

json to_json(const IterationLog& l) {
  json evaluations = json::array();
  for (const EpisodeLog& e : l.evaluations) evaluations.push_back(to_json(e));
  return {{"iteration", l.iteration},
          {"verdict", to_string(l.verdict)},
          {"xi", l.xi},
          {"next_xi", l.next_xi},
          {"predicted_return", number(l.predicted_return)},
          {"predicted_risk", number(l.predicted_risk)},
          {"predicted_risk_error", l.predicted_risk_error},
          {"model", to_json(l.model)},
          {"policy", to_json(l.policy)},
          {"rollout", l.rollout ? to_json(*l.rollout) : json(nullptr)},
          {"evaluations", evaluations},
          {"evaluation_mean_return", l.evaluation_mean_return},
          {"rollout_seconds", l.rollout_seconds},
          {"evaluation_seconds", l.evaluation_seconds},
          {"seconds", l.seconds}};
}

json log_to_json(const std::vector<IterationLog>& log) {
  json out = json::array();
  for (const IterationLog& l : log) out.push_back(to_json(l));
  return out;
}

json to_json(const PlannedRollout& r) {
  return {{"iteration", r.iteration},
          {"mean", matrix_json(r.mean)},
          {"variance", matrix_json(r.variance)},
          {"executed", matrix_json(r.executed)}};
}

json to_json(const TrainingState& s) {
  json data = json::array();
  for (const envs::Transition& t : s.data.transitions())
    data.push_back(
        {{"episode", t.episode}, {"x", vector_json(t.x)}, {"u", vector_json(t.u)}, {"x_next", vector_json(t.x_next)}});
  json random = json::array();
  for (const EpisodeLog& e : s.random_rollouts) random.push_back(to_json(e));
  json executed = json::array();
  for (const Eigen::VectorXd& p : s.executed_params) executed.push_back(vector_json(p));
  return {{"format", "safepilco-checkpoint-1"},
          {"task_name", s.task_name},
          {"seed", s.seed},
          {"iterations_done", s.iterations_done},
          {"episodes_started", s.episodes_started},
          {"xi", s.xi},
          {"new_data", s.new_data},
          {"norm_mean", vector_json(s.norm_mean)},
          {"norm_std", vector_json(s.norm_std)},
          {"state_dim", s.data.state_dim()},
          {"action_dim", s.data.action_dim()},
          {"data", data},
          {"policy_params", vector_json(s.policy_params)},
          {"accepted_params", vector_json(s.accepted_params)},
          {"executed_params", executed},
          {"accepted_risk", number(s.accepted_risk)},
          {"model_hyp", matrix_json(s.model_hyp)},
          {"model_inducing", matrix_json(s.model_inducing)},
          {"blocked_episodes", s.blocked_episodes},
          {"violation_episodes", s.violation_episodes},
          {"violation_steps", s.violation_steps},
          {"evaluation_violation_steps", s.evaluation_violation_steps},
          {"random_rollouts", random},
          {"log", log_to_json(s.log)},
          {"planned_rollout", s.planned_rollout ? to_json(*s.planned_rollout) : json(nullptr)}};
}

TrainingState training_state_from_json(const json& j) {
  if (get<std::string>(j, "format") != "safepilco-checkpoint-1")
    throw std::invalid_argument("checkpoint: unknown format (expected safepilco-checkpoint-1)");
  TrainingState s;
  s.task_name = get<std::string>(j, "task_name");
  s.seed = get<std::uint64_t>(j, "seed");
  s.iterations_done = get<int>(j, "iterations_done");
  s.episodes_started = get<std::int64_t>(j, "episodes_started");
  s.xi = get<double>(j, "xi");
  s.new_data = get<bool>(j, "new_data");
  s.norm_mean = vector_from(j, "norm_mean");
  s.norm_std = vector_from(j, "norm_std");
  s.data = envs::TransitionDataset(get<Eigen::Index>(j, "state_dim"), get<Eigen::Index>(j, "action_dim"));
  for (const json& t : at(j, "data"))
    s.data.add(get<std::int64_t>(t, "episode"), vector_from(t, "x"), vector_from(t, "u"), vector_from(t, "x_next"));
  s.policy_params = vector_from(j, "policy_params");
  s.accepted_params = vector_from(j, "accepted_params");
  // Absent in checkpoints written before policy_optimiser.start existed: the history starts now.
  if (j.contains("executed_params")) {
    for (const std::vector<double>& v : get<std::vector<std::vector<double>>>(j, "executed_params"))
      s.executed_params.push_back(Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
  }
  s.accepted_risk = risk_from(j, "accepted_risk");
  s.model_hyp = matrix_from(j, "model_hyp");
  s.model_inducing = matrix_from(j, "model_inducing");
  s.blocked_episodes = get<int>(j, "blocked_episodes");
  s.violation_episodes = get<int>(j, "violation_episodes");
  s.violation_steps = get<int>(j, "violation_steps");
  s.evaluation_violation_steps = get<int>(j, "evaluation_violation_steps");
  for (const json& e : at(j, "random_rollouts")) s.random_rollouts.push_back(episode_from(e));
  for (const json& l : at(j, "log")) s.log.push_back(iteration_from(l));
  // Checkpoints written before rollout.svg existed have no key: no planned rollout yet.
  if (j.contains("planned_rollout") && !j.at("planned_rollout").is_null()) {
    const json& r = j.at("planned_rollout");
    s.planned_rollout = PlannedRollout{get<int>(r, "iteration"), matrix_from(r, "mean"), matrix_from(r, "variance"),
                                       matrix_from(r, "executed")};
  }
  if (s.iterations_done != static_cast<int>(s.log.size()))
    throw std::invalid_argument("checkpoint: iterations_done does not match the log");
  return s;
}

}  // namespace safepilco::learn
