#include "safepilco/envs/wrappers.h"

#include <stdexcept>
#include <utility>

namespace safepilco::envs {
namespace {

std::unique_ptr<Env> require(std::unique_ptr<Env> inner, const char* wrapper) {
  if (!inner) throw std::invalid_argument(std::string(wrapper) + ": no environment to wrap");
  return inner;
}

}  // namespace

NormalisedEnv::NormalisedEnv(std::unique_ptr<Env> inner, Eigen::VectorXd mean, Eigen::VectorXd std)
    : inner_(require(std::move(inner), "NormalisedEnv")), mean_(std::move(mean)), std_(std::move(std)) {
  const Eigen::Index dim = inner_->observation_space().dim();
  if (mean_.size() != dim || std_.size() != dim) {
    throw std::invalid_argument("NormalisedEnv: mean and std need " + std::to_string(dim) + " entries for " +
                                inner_->name());
  }
  if (!mean_.allFinite() || !std_.allFinite() || (std_.array() <= 0.0).any()) {
    throw std::invalid_argument("NormalisedEnv: mean must be finite and std positive and finite");
  }
}

Eigen::VectorXd NormalisedEnv::normalise(const Eigen::VectorXd& x) const {
  return ((x - mean_).array() / std_.array()).matrix();
}

Eigen::VectorXd NormalisedEnv::denormalise(const Eigen::VectorXd& z) const {
  return (z.array() * std_.array()).matrix() + mean_;
}

Eigen::VectorXd NormalisedEnv::reset(std::optional<std::uint64_t> seed) { return normalise(inner_->reset(seed)); }

StepResult NormalisedEnv::step(const Eigen::VectorXd& action) {
  StepResult result = inner_->step(action);
  result.observation = normalise(result.observation);
  return result;
}

Box NormalisedEnv::observation_space() const {
  const Box raw = inner_->observation_space();
  return {normalise(raw.low), normalise(raw.high)};  // std > 0 keeps low <= high
}

TimeLimit::TimeLimit(std::unique_ptr<Env> inner, int max_steps)
    : inner_(require(std::move(inner), "TimeLimit")), max_steps_(max_steps) {
  if (max_steps_ < 1) throw std::invalid_argument("TimeLimit: max_steps must be at least 1");
}

Eigen::VectorXd TimeLimit::reset(std::optional<std::uint64_t> seed) {
  elapsed_ = 0;
  return inner_->reset(seed);
}

StepResult TimeLimit::step(const Eigen::VectorXd& action) {
  StepResult result = inner_->step(action);
  ++elapsed_;
  if (elapsed_ >= max_steps_) result.truncated = true;
  return result;
}

}  // namespace safepilco::envs
