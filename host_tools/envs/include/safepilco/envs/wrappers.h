// Wrappers around an Env: state normalisation and a time limit. The action repeat (SUBS) is the
// episode driver's (episode_driver.h), which checks the states between two decisions too.
#ifndef SAFEPILCO_ENVS_WRAPPERS_H_
#define SAFEPILCO_ENVS_WRAPPERS_H_

#include <memory>

#include "safepilco/envs/env.h"

namespace safepilco::envs {

// Observations (x - mean) / std, as the reference's Normalised_Env. Actions pass unchanged.
class NormalisedEnv final : public Env {
 public:
  // std must be positive and finite; sizes must match the observation dimension.
  NormalisedEnv(std::unique_ptr<Env> inner, Eigen::VectorXd mean, Eigen::VectorXd std);
  Eigen::VectorXd reset(std::optional<std::uint64_t> seed = std::nullopt) override;
  StepResult step(const Eigen::VectorXd& action) override;
  Box observation_space() const override;
  Box action_space() const override { return inner_->action_space(); }
  std::string name() const override { return inner_->name(); }
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::VectorXd& std() const { return std_; }
  Eigen::VectorXd normalise(const Eigen::VectorXd& x) const;
  Eigen::VectorXd denormalise(const Eigen::VectorXd& z) const;

 private:
  std::unique_ptr<Env> inner_;
  Eigen::VectorXd mean_;
  Eigen::VectorXd std_;
};

// Ends an episode with truncated = true after `max_steps` steps (gymnasium's TimeLimit).
class TimeLimit final : public Env {
 public:
  TimeLimit(std::unique_ptr<Env> inner, int max_steps);
  Eigen::VectorXd reset(std::optional<std::uint64_t> seed = std::nullopt) override;
  StepResult step(const Eigen::VectorXd& action) override;
  Box observation_space() const override { return inner_->observation_space(); }
  Box action_space() const override { return inner_->action_space(); }
  std::string name() const override { return inner_->name(); }
  int max_steps() const { return max_steps_; }
  int elapsed_steps() const { return elapsed_; }

 private:
  std::unique_ptr<Env> inner_;
  int max_steps_;
  int elapsed_ = 0;
};

}  // namespace safepilco::envs

#endif  // SAFEPILCO_ENVS_WRAPPERS_H_
