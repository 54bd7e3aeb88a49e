// How training, `safepilco eval` and the PIL driver run a plant: one control decision at a time,
// each decision's action held for SUBS env steps (stopping when the episode ends), and every
// state the plant reports, the reset's and every sub-step's, checked: a non-finite state is an
// error, and one outside the task's safe set is a violation. One driver, so the three count
// steps, returns and violations alike, also when SUBS > 1, where a violation can begin and end
// between two decisions.
#ifndef SAFEPILCO_ENVS_EPISODE_DRIVER_H_
#define SAFEPILCO_ENVS_EPISODE_DRIVER_H_

#include <Eigen/Dense>
#include <cstdint>

#include "safepilco/envs/env.h"
#include "safepilco/safe_set.h"

namespace safepilco::envs {

class EpisodeDriver {
 public:
  // `subs` >= 1 (std::invalid_argument otherwise). An empty safe set counts nothing. The plant
  // and the safe set must outlive the driver.
  EpisodeDriver(Env& plant, int subs, const SafeSet& safe_set);

  // Resets the plant with `seed` and the counts, and checks the first state.
  Eigen::VectorXd reset(std::uint64_t seed);
  // One decision: `action` for up to `subs` env steps; the rewards are summed, the result's
  // observation and flags are the last step's. Throws std::runtime_error naming the env when the
  // plant reports a non-finite state.
  StepResult apply(const Eigen::VectorXd& action);
  // States outside the safe set since the last reset.
  int violations() const { return violations_; }
  // Env steps (sub-steps) since the last reset.
  int env_steps() const { return env_steps_; }
  // The sum of every env step's reward since the last reset, in step order (the reference's
  // ep_return_full; summing the decisions' rewards instead can differ in the last bits).
  double episode_return() const { return episode_return_; }

 private:
  void observe(const Eigen::VectorXd& state);

  Env* plant_;
  int subs_;
  const SafeSet* safe_set_;
  int violations_ = 0;
  int env_steps_ = 0;
  double episode_return_ = 0.0;
};

}  // namespace safepilco::envs

#endif  // SAFEPILCO_ENVS_EPISODE_DRIVER_H_
