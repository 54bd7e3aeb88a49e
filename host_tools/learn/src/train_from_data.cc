#include "safepilco/learn/train_from_data.h"

#include <stdexcept>
#include <string>

#include "offline_training.h"

namespace safepilco::learn {

RunResult train_from_data(const TaskConfig& task, const envs::TransitionDataset& raw, Eigen::Index state_dim,
                          Eigen::Index action_dim, const OfflineOptions& options) {
  if (raw.empty()) throw std::invalid_argument("data: no transitions");
  if (raw.state_dim() != state_dim || raw.action_dim() != action_dim) {
    throw std::invalid_argument("data: " + std::to_string(raw.state_dim()) + " state and " +
                                std::to_string(raw.action_dim()) + " action columns, the task's plant has " +
                                std::to_string(state_dim) + " and " + std::to_string(action_dim));
  }
  if (options.max_attempts < 1) throw std::invalid_argument("max_attempts must be at least 1");
  RunOptions run;
  run.seed = options.seed;
  run.hooks.on_progress = options.hooks.on_progress;
  return detail::train_offline(task, raw, run, options.max_attempts);
}

}  // namespace safepilco::learn
