// Gymnasium-style environment interface for the trainer. Each environment owns its RNG, seeded
// by reset(seed), so that a run with the same seed reproduces bit for bit.
#ifndef SAFEPILCO_ENVS_ENV_H_
#define SAFEPILCO_ENVS_ENV_H_

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace safepilco::envs {

struct Box {
  Eigen::VectorXd low;
  Eigen::VectorXd high;
  Eigen::Index dim() const { return low.size(); }
};

struct StepResult {
  Eigen::VectorXd observation;
  double reward = 0.0;
  bool terminated = false;  // the task reached a terminal state (e.g. the pole fell)
  bool truncated = false;   // a time limit or external cut ended the episode
};

class Env {
 public:
  virtual ~Env() = default;
  // Starts an episode. With a seed the env's RNG is re-seeded first; without, it continues.
  virtual Eigen::VectorXd reset(std::optional<std::uint64_t> seed = std::nullopt) = 0;
  virtual StepResult step(const Eigen::VectorXd& action) = 0;
  virtual Box observation_space() const = 0;
  virtual Box action_space() const = 0;
  virtual std::string name() const = 0;
};

}  // namespace safepilco::envs

#endif  // SAFEPILCO_ENVS_ENV_H_
