#include "safepilco/envs/episode_driver.h"

#include <stdexcept>
#include <string>
#include <vector>

#include "safepilco/safety_gate.h"

namespace safepilco::envs {

EpisodeDriver::EpisodeDriver(Env& plant, int subs, const SafeSet& safe_set)
    : plant_(&plant), subs_(subs), safe_set_(&safe_set) {
  if (subs < 1) throw std::invalid_argument("episode driver: subs must be at least 1, got " + std::to_string(subs));
}

Eigen::VectorXd EpisodeDriver::reset(std::uint64_t seed) {
  violations_ = 0;
  env_steps_ = 0;
  episode_return_ = 0.0;
  Eigen::VectorXd state = plant_->reset(seed);
  observe(state);
  return state;
}

StepResult EpisodeDriver::apply(const Eigen::VectorXd& action) {
  StepResult result;
  double reward = 0.0;
  for (int s = 0; s < subs_; ++s) {
    result = plant_->step(action);
    ++env_steps_;
    observe(result.observation);
    reward += result.reward;
    episode_return_ += result.reward;
    if (result.done()) break;
  }
  result.reward = reward;
  return result;
}

// The safe set in float32, as the device's gate sees the state.
void EpisodeDriver::observe(const Eigen::VectorXd& state) {
  if (!state.allFinite()) throw std::runtime_error("environment " + plant_->name() + " returned a non-finite state");
  if (safe_set_->count == 0) return;
  std::vector<float> x(static_cast<std::size_t>(state.size()));
  for (Eigen::Index d = 0; d < state.size(); ++d) x[static_cast<std::size_t>(d)] = static_cast<float>(state[d]);
  if (!safe_set_contains(*safe_set_, x.data(), x.size())) ++violations_;
}

}  // namespace safepilco::envs
