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

// An axis-aligned box [low, high]; unbounded dimensions hold -inf / +inf.
struct Box {
  Eigen::VectorXd low;
  Eigen::VectorXd high;
  Eigen::Index dim() const { return low.size(); }
  bool contains(const Eigen::VectorXd& v) const {
    return v.size() == dim() && (v.array() >= low.array()).all() && (v.array() <= high.array()).all();
  }
  Eigen::VectorXd clip(const Eigen::VectorXd& v) const { return v.cwiseMax(low).cwiseMin(high); }
  bool bounded() const { return low.allFinite() && high.allFinite(); }
};

struct StepResult {
  Eigen::VectorXd observation;
  double reward = 0.0;
  bool terminated = false;  // the task reached a terminal state (e.g. the pole fell)
  bool truncated = false;   // a time limit or external cut ended the episode
  bool done() const { return terminated || truncated; }
};

class Env {
 public:
  virtual ~Env() = default;
  // Starts an episode. With a seed the env's RNG is re-seeded first; without, it continues.
  virtual Eigen::VectorXd reset(std::optional<std::uint64_t> seed = std::nullopt) = 0;
  // Advances one environment step. An action of the wrong size or with NaN/inf entries throws
  // std::invalid_argument; stepping before the first reset() throws std::logic_error.
  virtual StepResult step(const Eigen::VectorXd& action) = 0;
  virtual Box observation_space() const = 0;
  virtual Box action_space() const = 0;
  virtual std::string name() const = 0;
};

// Throws std::invalid_argument naming `env_name` if `action` has the wrong size for `space` or
// a non-finite entry. Every native env calls it at the top of step().
void check_action(const std::string& env_name, const Box& space, const Eigen::VectorXd& action);
// Throws std::logic_error naming `env_name` unless reset() has been called.
void check_started(const std::string& env_name, bool started);

}  // namespace safepilco::envs

#endif  // SAFEPILCO_ENVS_ENV_H_
