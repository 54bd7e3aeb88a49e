#include "safepilco/envs/dataset.h"

#include <stdexcept>
#include <string>

namespace safepilco::envs {
namespace {

void check_vector(const char* what, const Eigen::VectorXd& v, Eigen::Index expected) {
  if (v.size() != expected) {
    throw std::invalid_argument(std::string("TransitionDataset: ") + what + " has " + std::to_string(v.size()) +
                                " entries, expected " + std::to_string(expected));
  }
  if (!v.allFinite()) {
    throw std::invalid_argument(std::string("TransitionDataset: ") + what + " has a NaN or infinite entry");
  }
}

}  // namespace

TransitionDataset::TransitionDataset(Eigen::Index state_dim, Eigen::Index action_dim)
    : state_dim_(state_dim), action_dim_(action_dim) {
  if (state_dim < 1 || action_dim < 1) {
    throw std::invalid_argument("TransitionDataset: state and action dimensions must be >= 1");
  }
}

void TransitionDataset::add(std::int64_t episode, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                            const Eigen::VectorXd& x_next) {
  if (episode < 0) {
    throw std::invalid_argument("TransitionDataset: negative episode id " + std::to_string(episode));
  }
  if (!rows_.empty() && episode < rows_.back().episode) {
    throw std::invalid_argument("TransitionDataset: episode " + std::to_string(episode) + " after episode " +
                                std::to_string(rows_.back().episode) + " (episode ids must not decrease)");
  }
  check_vector("x", x, state_dim_);
  check_vector("u", u, action_dim_);
  check_vector("x_next", x_next, state_dim_);
  rows_.push_back({episode, x, u, x_next});
}

void TransitionDataset::append(const TransitionDataset& other) {
  if (other.state_dim_ != state_dim_ || other.action_dim_ != action_dim_) {
    throw std::invalid_argument("TransitionDataset: cannot append a dataset of other dimensions");
  }
  for (const Transition& t : other.rows_) add(t.episode, t.x, t.u, t.x_next);
}

Eigen::MatrixXd TransitionDataset::inputs() const {
  Eigen::MatrixXd out(size(), state_dim_ + action_dim_);
  for (Eigen::Index i = 0; i < size(); ++i) {
    out.row(i) << (*this)[i].x.transpose(), (*this)[i].u.transpose();
  }
  return out;
}

Eigen::MatrixXd TransitionDataset::targets() const { return next_states() - states(); }

Eigen::MatrixXd TransitionDataset::states() const {
  Eigen::MatrixXd out(size(), state_dim_);
  for (Eigen::Index i = 0; i < size(); ++i) out.row(i) = (*this)[i].x.transpose();
  return out;
}

Eigen::MatrixXd TransitionDataset::actions() const {
  Eigen::MatrixXd out(size(), action_dim_);
  for (Eigen::Index i = 0; i < size(); ++i) out.row(i) = (*this)[i].u.transpose();
  return out;
}

Eigen::MatrixXd TransitionDataset::next_states() const {
  Eigen::MatrixXd out(size(), state_dim_);
  for (Eigen::Index i = 0; i < size(); ++i) out.row(i) = (*this)[i].x_next.transpose();
  return out;
}

std::vector<std::int64_t> TransitionDataset::episode_ids() const {
  std::vector<std::int64_t> ids;
  for (const Transition& t : rows_) {
    if (ids.empty() || ids.back() != t.episode) ids.push_back(t.episode);
  }
  return ids;
}

}  // namespace safepilco::envs
