// How `safepilco eval` and the PIL driver drive a plant: each control decision's action is held
// for SUBS env steps (stopping when the episode ends), and every state the plant reports, the
// reset's and every sub-step's, is checked against the task's safe set. That is how the trainer
// counts violations (learn/episodes.cc), so the three agree also when SUBS > 1, where a
// violation can begin and end between two decisions.
#ifndef SAFEPILCO_PIL_MONITORED_PLANT_H_
#define SAFEPILCO_PIL_MONITORED_PLANT_H_

#include <Eigen/Dense>
#include <cstdint>

#include "safepilco/envs/env.h"
#include "safepilco/safe_set.h"

namespace safepilco::pil {

class MonitoredPlant {
 public:
  // `subs` >= 1 (std::invalid_argument otherwise). An empty safe set counts nothing.
  MonitoredPlant(envs::Env& plant, int subs, const SafeSet& safe_set);

  // Resets the plant with `seed` and the violation count, and checks the first state.
  Eigen::VectorXd reset(std::uint64_t seed);
  // One decision: `action` for up to `subs` env steps; the rewards are summed, the result's
  // observation and flags are the last step's.
  envs::StepResult apply(const Eigen::VectorXd& action);
  // States outside the safe set since the last reset.
  int violations() const { return violations_; }

 private:
  void observe(const Eigen::VectorXd& state);

  envs::Env* plant_;
  int subs_;
  const SafeSet* safe_set_;
  int violations_ = 0;
};

}  // namespace safepilco::pil

#endif  // SAFEPILCO_PIL_MONITORED_PLANT_H_
