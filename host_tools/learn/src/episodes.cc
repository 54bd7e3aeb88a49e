#include "episodes.h"

#include "safepilco/envs/episode_driver.h"

namespace safepilco::learn::detail {

Eigen::VectorXd Coordinates::to_planning(const Eigen::VectorXd& raw) const {
  if (mean.size() == 0) return raw;
  return ((raw - mean).array() / std.array()).matrix();
}

Eigen::VectorXd Coordinates::to_raw(const Eigen::VectorXd& planning) const {
  if (mean.size() == 0) return planning;
  return mean + std.cwiseProduct(planning);
}

EpisodeLog run_episode(envs::Env& env, const Coordinates& coordinates, const EpisodeSpec& spec,
                       const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& policy,
                       EpisodeTransitions* transitions) {
  static const SafeSet kEverything{};
  envs::EpisodeDriver driver(env, spec.subs, spec.raw_safe_set ? *spec.raw_safe_set : kEverything);
  EpisodeLog log;
  Eigen::VectorXd raw = driver.reset(spec.reset_seed);
  std::vector<Eigen::VectorXd> xs, us, next;
  for (int k = 0; k < spec.decisions; ++k) {
    const Eigen::VectorXd x = coordinates.to_planning(raw);
    const Eigen::VectorXd u = policy(x);
    const envs::StepResult r = driver.apply(u);
    raw = r.observation;
    log.terminated = r.terminated;
    xs.push_back(x);
    us.push_back(u);
    next.push_back(coordinates.to_planning(raw));
    if (r.done()) break;
  }
  log.return_full = driver.episode_return();
  log.steps = driver.env_steps();
  log.violation_steps = driver.violations();
  if (transitions) {
    const auto n = static_cast<Eigen::Index>(xs.size());
    transitions->x.resize(n, n ? xs[0].size() : 0);
    transitions->u.resize(n, n ? us[0].size() : 0);
    transitions->x_next.resize(n, n ? next[0].size() : 0);
    for (Eigen::Index i = 0; i < n; ++i) {
      transitions->x.row(i) = xs[static_cast<std::size_t>(i)].transpose();
      transitions->u.row(i) = us[static_cast<std::size_t>(i)].transpose();
      transitions->x_next.row(i) = next[static_cast<std::size_t>(i)].transpose();
    }
  }
  return log;
}

}  // namespace safepilco::learn::detail
