// Training's episodes on the environment: random exploration or the current policy, driven by
// envs::EpisodeDriver (the action repeat and the safe-set check of every environment step, as
// `eval` and `pil` do), recorded as transitions in planning coordinates.
#ifndef SAFEPILCO_LEARN_SRC_EPISODES_H_
#define SAFEPILCO_LEARN_SRC_EPISODES_H_

#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <vector>

#include "safepilco/envs/env.h"
#include "safepilco/learn/trainer.h"
#include "safepilco/safe_set.h"

namespace safepilco::learn::detail {

// Planning coordinates x~ = (x - mean) / std; empty mean/std: identity.
struct Coordinates {
  Eigen::VectorXd mean, std;
  Eigen::VectorXd to_planning(const Eigen::VectorXd& raw) const;
  Eigen::VectorXd to_raw(const Eigen::VectorXd& planning) const;
};

struct EpisodeTransitions {
  Eigen::MatrixXd x, u, x_next;  // planning coordinates, one row per decision
};

struct EpisodeSpec {
  int decisions = 0;
  int subs = 1;
  std::uint64_t reset_seed = 0;
  const SafeSet* raw_safe_set = nullptr;  // raw coordinates; null or empty: no violation counting
};

// `policy` maps the planning-coordinate state to an action. Throws std::runtime_error naming the
// env if it returns a non-finite observation.
EpisodeLog run_episode(envs::Env& env, const Coordinates& coordinates, const EpisodeSpec& spec,
                       const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& policy,
                       EpisodeTransitions* transitions);

}  // namespace safepilco::learn::detail

#endif  // SAFEPILCO_LEARN_SRC_EPISODES_H_
