#include "safepilco/cli/evaluation.h"

#include <cmath>
#include <stdexcept>

#include "safepilco/cli/exit_code.h"
#include "safepilco/controller.h"
#include "safepilco/envs/episode_driver.h"
#include "safepilco/envs/registry.h"
#include "safepilco/predictive_gate.h"

namespace safepilco::cli {
namespace {

ControllerConfig controller_config(const envs::Env& plant) {
  const envs::Box actions = plant.action_space();
  ControllerConfig config;
  config.state_dim = static_cast<std::uint8_t>(plant.observation_space().dim());
  config.action_dim = static_cast<std::uint8_t>(actions.dim());
  for (Eigen::Index a = 0; a < actions.dim(); ++a) {
    config.action_lo[a] = static_cast<float>(actions.low(a));
    config.action_hi[a] = static_cast<float>(actions.high(a));
  }
  // Zero action as the fallback (inside every task's bounds); forced exports are evaluated too,
  // `inspect` shows the override.
  config.accept_forced_export = true;
  if (validate(config) != ConfigError::kOk) {
    throw CliError(ExitCode::kInternal, plant.name() + ": action space unusable for the runtime controller");
  }
  return config;
}

bool intervened(const StepStatus& status) { return !status.used_policy() || status.adjustments != kAdjustNone; }

EvalEpisode run_episode(Controller& controller, const TaskFile& task, envs::Env& plant, int steps, std::uint64_t seed) {
  EvalEpisode episode;
  controller.reset_latch();
  envs::EpisodeDriver driver(plant, task.config.subs, task.config.constraints);
  Eigen::VectorXd x = driver.reset(seed);
  const auto D = static_cast<std::size_t>(x.size());
  const std::size_t U = static_cast<std::size_t>(plant.action_space().dim());
  std::vector<float> state(D), action(U);
  for (int t = 0; t < steps; ++t) {
    for (std::size_t d = 0; d < D; ++d) state[d] = static_cast<float>(x(static_cast<Eigen::Index>(d)));
    const std::uint32_t judged_before = controller.counters().predictive_checks;
    const StepStatus status = controller.step(state.data(), action.data());
    EvalStep record;
    record.predicted_risk = controller.step_risk(judged_before);
    record.state.assign(state.begin(), state.end());
    record.action.assign(action.begin(), action.end());
    record.intervened = intervened(status);
    episode.interventions += record.intervened ? 1 : 0;
    const Eigen::VectorXd u =
        Eigen::Map<const Eigen::VectorXf>(action.data(), static_cast<Eigen::Index>(U)).cast<double>();
    const envs::StepResult result = driver.apply(u);
    episode.episode_return += result.reward;
    episode.trace.push_back(std::move(record));
    ++episode.steps;
    x = result.observation;
    if (result.done()) {
      episode.terminated = result.terminated;
      break;
    }
  }
  episode.violations = driver.violations();
  return episode;
}

}  // namespace

PredictiveGate predictive_mode(EvalGate gate) {
  switch (gate) {
    case EvalGate::kPlain: return PredictiveGate::kOff;
    case EvalGate::kPredictive: return PredictiveGate::kFallback;
    case EvalGate::kPredictiveShrink: return PredictiveGate::kShrink;
  }
  return PredictiveGate::kOff;
}

std::unique_ptr<envs::Env> make_plant(const TaskFile& task) {
  std::unique_ptr<envs::Env> env;
  try {
    env = envs::make_env(task.config.env, task.env_options);
  } catch (const std::invalid_argument& error) {
    throw CliError(ExitCode::kInvalidTask, task.source + ": env: " + error.what());
  }
  if (env->observation_space().dim() != task.state_dim || env->action_space().dim() != task.action_dim) {
    throw CliError(ExitCode::kInvalidTask,
                   task.source + ": env: '" + task.config.env +
                       "' has D=" + std::to_string(env->observation_space().dim()) +
                       ", U=" + std::to_string(env->action_space().dim()) + " but the task file declares state_dim=" +
                       std::to_string(task.state_dim) + ", action_dim=" + std::to_string(task.action_dim));
  }
  return env;
}

EvalOptions default_eval_options(const TaskFile& task) {
  const learn::TaskConfig& c = task.config;
  EvalOptions options;
  options.episodes = std::max(1, c.eval_runs);
  options.steps = c.eval_length > 0 ? c.eval_length : (c.rollout_length > 0 ? c.rollout_length : c.horizon);
  return options;
}

void check_blob_fits(const BlobFile& blob, const envs::Env& plant, const TaskFile& task) {
  const Policy& policy = blob.blob->policy;
  const Eigen::Index D = plant.observation_space().dim(), U = plant.action_space().dim();
  if (policy.state_dim != D || policy.action_dim != U) {
    throw CliError(ExitCode::kMismatch, blob.path + ": blob has state dim " + std::to_string(policy.state_dim) +
                                            " and action dim " + std::to_string(policy.action_dim) + ", but task '" +
                                            task.config.name + "' has " + std::to_string(D) + " and " +
                                            std::to_string(U));
  }
}

EvalReport evaluate_blob(const BlobFile& blob, const TaskFile& task, envs::Env& plant, const EvalOptions& options) {
  check_blob_fits(blob, plant, task);
  ControllerConfig config = controller_config(plant);
  if (!options.fallback_action.empty()) {
    if (options.fallback_action.size() != static_cast<std::size_t>(config.action_dim)) {
      throw CliError(ExitCode::kUsage, "--fallback-action: " + std::to_string(options.fallback_action.size()) +
                                           " values for " + std::to_string(config.action_dim) + " actions");
    }
    for (std::size_t a = 0; a < config.action_dim; ++a)
      config.fallback.offset[a] = static_cast<float>(options.fallback_action[a]);
    if (validate(config) != ConfigError::kOk) {
      throw CliError(ExitCode::kUsage, "--fallback-action: outside the plant's action bounds");
    }
  }
  auto models = std::make_unique<GateModel[]>(2);
  if (options.gate != EvalGate::kPlain) {
    if (blob.model == nullptr || !blob.model->present()) {
      throw CliError(ExitCode::kUsage, blob.path +
                                           ": --gate predictive needs a blob with a dynamics model (format 2.1: "
                                           "safepilco export --gate-model-points M)");
    }
    config.predictive = predictive_mode(options.gate);
    config.gate_models = models.get();
    config.predictive_step = predictive_gate_step;
  }
  auto controller = std::make_unique<Controller>(config);
  const LoadResult loaded = controller->load(blob.bytes.data(), blob.bytes.size());
  if (!loaded.ok()) {
    throw CliError(ExitCode::kInvalidBlob,
                   blob.path + ": the runtime controller refused the blob: " + std::string(to_string(loaded.error)));
  }
  EvalReport report;
  for (int e = 0; e < options.episodes; ++e) {
    report.episodes.push_back(
        run_episode(*controller, task, plant, options.steps, options.seed + static_cast<std::uint64_t>(e)));
    const EvalEpisode& episode = report.episodes.back();
    report.mean_return += episode.episode_return / options.episodes;
    report.steps += episode.steps;
    report.violations += episode.violations;
    report.violating_episodes += episode.violations > 0 ? 1 : 0;
    report.interventions += episode.interventions;
  }
  report.predictive_checks = static_cast<int>(controller->counters().predictive_checks);
  report.predicted_unsafe = static_cast<int>(controller->counters().predicted_unsafe);
  report.shrunk = static_cast<int>(controller->counters().shrunk);
  double squares = 0.0;
  for (const EvalEpisode& episode : report.episodes) {
    squares += (episode.episode_return - report.mean_return) * (episode.episode_return - report.mean_return);
  }
  report.std_return = std::sqrt(squares / options.episodes);
  return report;
}

}  // namespace safepilco::cli
