#include <algorithm>
#include <cmath>

#include "safepilco/blob_error.h"
#include "safepilco/envs/episode_driver.h"
#include "safepilco/pil/pil.h"
#include "safepilco/pil/session.h"
#include "safepilco/safety_gate.h"

namespace safepilco::pil {
namespace {

std::vector<float> to_floats(const Eigen::VectorXd& values) {
  std::vector<float> out(static_cast<std::size_t>(values.size()));
  for (Eigen::Index i = 0; i < values.size(); ++i) out[static_cast<std::size_t>(i)] = static_cast<float>(values[i]);
  return out;
}

void copy_sized(const std::vector<float>& from, std::size_t expected, float* to, const char* what) {
  if (from.empty()) return;
  if (from.size() != expected) {
    throw PilError(std::string("pil: ") + what + " has " + std::to_string(from.size()) + " values, expected " +
                   std::to_string(expected));
  }
  std::copy(from.begin(), from.end(), to);
}

PlantConfig plant_config(const envs::Env& plant, const PilOptions& options) {
  const envs::Box states = plant.observation_space();
  const envs::Box actions = plant.action_space();
  if (states.dim() < 1 || static_cast<std::size_t>(states.dim()) > kMaxStateDim || actions.dim() < 1 ||
      static_cast<std::size_t>(actions.dim()) > kMaxActionDim) {
    throw PilError("pil: plant " + plant.name() + " has " + std::to_string(states.dim()) + " states and " +
                   std::to_string(actions.dim()) + " actions; the firmware holds at most " +
                   std::to_string(kMaxStateDim) + " and " + std::to_string(kMaxActionDim));
  }
  PlantConfig config;
  config.state_dim = static_cast<std::uint8_t>(states.dim());
  config.action_dim = static_cast<std::uint8_t>(actions.dim());
  config.accept_forced_export = options.accept_forced_export;
  config.predictive = static_cast<std::uint8_t>(options.predictive);
  for (std::size_t a = 0; a < config.action_dim; ++a) {
    const auto i = static_cast<Eigen::Index>(a);
    config.action_lo[a] = static_cast<float>(actions.low[i]);
    config.action_hi[a] = static_cast<float>(actions.high[i]);
    const bool zero_inside = config.action_lo[a] <= 0.0f && 0.0f <= config.action_hi[a];
    config.offset[a] = zero_inside ? 0.0f : 0.5f * (config.action_lo[a] + config.action_hi[a]);
  }
  copy_sized(options.fallback_offset, config.action_dim, config.offset, "fallback offset");
  copy_sized(options.fallback_gain, std::size_t{config.action_dim} * config.state_dim, config.gain, "fallback gain");
  copy_sized(options.fallback_setpoint, config.state_dim, config.setpoint, "fallback setpoint");
  return config;
}

InstructionStats summarise(std::vector<std::uint32_t> counts) {
  InstructionStats stats;
  if (counts.empty()) return stats;
  std::sort(counts.begin(), counts.end());
  stats.min = counts.front();
  stats.max = counts.back();
  stats.median = counts[counts.size() / 2];
  return stats;
}

EpisodeReport run_episode(PilSession& session, envs::Env& plant, const PilOptions& options, std::uint64_t seed,
                          std::vector<std::uint32_t>& counts) {
  EpisodeReport episode;
  session.reset_gate();
  envs::EpisodeDriver driver(plant, options.subs, options.constraints);
  Eigen::VectorXd observation = driver.reset(seed);
  for (int t = 0; t < options.steps_per_episode; ++t) {
    StepRecord record;
    record.state = to_floats(observation);
    record.violation = !safe_set_contains(options.constraints, record.state.data(), record.state.size());
    const StepReply reply = session.step(record.state);
    record.action.assign(reply.action, reply.action + reply.action_dim);
    record.fallback_reason = reply.fallback_reason;
    record.adjustments = reply.adjustments;
    record.predicted_risk = reply.predicted_risk;
    record.instructions = reply.instructions;

    Eigen::VectorXd action(reply.action_dim);
    for (std::size_t a = 0; a < reply.action_dim; ++a) action[static_cast<Eigen::Index>(a)] = reply.action[a];
    const envs::StepResult result = driver.apply(action);
    record.reward = result.reward;

    episode.episode_return += result.reward;
    episode.interventions = static_cast<int>(reply.interventions);
    counts.push_back(reply.instructions);
    episode.trace.push_back(std::move(record));
    ++episode.steps;
    observation = result.observation;
    if (result.terminated && options.stop_on_termination) {
      episode.terminated = true;
      break;
    }
    if (result.truncated) break;
  }
  episode.violations = driver.violations();
  return episode;
}

}  // namespace

PilReport run_pil(envs::Env& plant, const std::vector<std::uint8_t>& blob, const PilOptions& options) {
  if (options.episodes < 1 || options.steps_per_episode < 1) {
    throw PilError("pil: episodes and steps per episode must be at least 1");
  }
  SessionOptions session_options;
  session_options.board = options.board;
  session_options.firmware = options.firmware.empty() ? default_firmware(options.board) : options.firmware;
  session_options.qemu = options.qemu;
  session_options.boot_timeout = options.boot_timeout;
  session_options.reply_timeout = options.reply_timeout;
  const PlantConfig config = plant_config(plant, options);

  PilSession session(session_options);
  session.configure(config);
  const CommitReply commit = session.upload(blob);
  if (commit.blob_error != 0) {
    const auto error = static_cast<BlobError>(commit.blob_error);
    const auto field = static_cast<BlobField>(commit.blob_field);
    throw PilError(std::string("pil: the firmware's loader refused the blob: ") + to_string(error) + " in " +
                   to_string(field) + " (index " + std::to_string(commit.index) + ", byte " +
                   std::to_string(commit.offset) + ")");
  }

  PilReport report;
  report.board = options.board;
  report.firmware = session_options.firmware;
  report.content_id = commit.content_id;
  std::vector<std::uint32_t> counts;
  for (int e = 0; e < options.episodes; ++e) {
    report.episodes.push_back(
        run_episode(session, plant, options, options.seed + static_cast<std::uint64_t>(e), counts));
    const EpisodeReport& episode = report.episodes.back();
    report.mean_return += episode.episode_return / options.episodes;
    report.violations += episode.violations;
    report.interventions += episode.interventions;
  }
  report.instructions = summarise(std::move(counts));
  const int status = session.shutdown();
  if (status != 0) {
    throw PilError("pil: the firmware did not stop cleanly (QEMU exit status " + std::to_string(status) + ")\n" +
                   session.console_log());
  }
  return report;
}

}  // namespace safepilco::pil
