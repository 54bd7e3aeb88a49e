#include "safepilco/pil/monitored_plant.h"

#include <stdexcept>
#include <string>
#include <vector>

#include "safepilco/safety_gate.h"

namespace safepilco::pil {

MonitoredPlant::MonitoredPlant(envs::Env& plant, int subs, const SafeSet& safe_set)
    : plant_(&plant), subs_(subs), safe_set_(&safe_set) {
  if (subs < 1) throw std::invalid_argument("monitored plant: subs must be at least 1, got " + std::to_string(subs));
}

Eigen::VectorXd MonitoredPlant::reset(std::uint64_t seed) {
  violations_ = 0;
  Eigen::VectorXd state = plant_->reset(seed);
  observe(state);
  return state;
}

envs::StepResult MonitoredPlant::apply(const Eigen::VectorXd& action) {
  envs::StepResult result;
  double reward = 0.0;
  for (int s = 0; s < subs_; ++s) {
    result = plant_->step(action);
    observe(result.observation);
    reward += result.reward;
    if (result.done()) break;
  }
  result.reward = reward;
  return result;
}

// In float32, as the runtime gate sees the state.
void MonitoredPlant::observe(const Eigen::VectorXd& state) {
  if (safe_set_->count == 0) return;
  std::vector<float> x(static_cast<std::size_t>(state.size()));
  for (Eigen::Index d = 0; d < state.size(); ++d) x[static_cast<std::size_t>(d)] = static_cast<float>(state[d]);
  if (!safe_set_contains(*safe_set_, x.data(), x.size())) ++violations_;
}

}  // namespace safepilco::pil
