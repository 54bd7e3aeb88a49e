#include "safepilco/envs/env.h"

#include <stdexcept>

namespace safepilco::envs {

void check_action(const std::string& env_name, const Box& space, const Eigen::VectorXd& action) {
  if (action.size() != space.dim()) {
    throw std::invalid_argument(env_name + ": action has " + std::to_string(action.size()) +
                                " entries, the action space has " + std::to_string(space.dim()));
  }
  if (!action.allFinite()) {
    throw std::invalid_argument(env_name + ": action has a NaN or infinite entry");
  }
}

void check_started(const std::string& env_name, bool started) {
  if (!started) throw std::logic_error(env_name + ": step() called before reset()");
}

}  // namespace safepilco::envs
