// Transitions (episode id, x, u, x') collected from rollouts or loaded from a plant's logs: the
// learning loop's training data and the CLI's data.csv.
#ifndef SAFEPILCO_ENVS_DATASET_H_
#define SAFEPILCO_ENVS_DATASET_H_

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

namespace safepilco::envs {

struct Transition {
  std::int64_t episode = 0;
  Eigen::VectorXd x;       // state at the decision
  Eigen::VectorXd u;       // action applied
  Eigen::VectorXd x_next;  // state after the (last sub-)step
};

class TransitionDataset {
 public:
  TransitionDataset(Eigen::Index state_dim, Eigen::Index action_dim);

  // Appends one transition. Throws std::invalid_argument for wrong sizes, non-finite values, a
  // negative episode id, or an episode id lower than the last one (episodes come in order;
  // transitions of one episode are contiguous).
  void add(std::int64_t episode, const Eigen::VectorXd& x, const Eigen::VectorXd& u, const Eigen::VectorXd& x_next);
  // Appends all of `other` (same dims; its episode ids must not go below ours).
  void append(const TransitionDataset& other);

  Eigen::Index size() const { return static_cast<Eigen::Index>(rows_.size()); }
  bool empty() const { return rows_.empty(); }
  Eigen::Index state_dim() const { return state_dim_; }
  Eigen::Index action_dim() const { return action_dim_; }
  const Transition& operator[](Eigen::Index i) const { return rows_[static_cast<std::size_t>(i)]; }
  const std::vector<Transition>& transitions() const { return rows_; }

  // Row-per-transition matrices for GP fitting.
  Eigen::MatrixXd inputs() const;       // n x (D + U): [x u]
  Eigen::MatrixXd targets() const;      // n x D: x' - x
  Eigen::MatrixXd states() const;       // n x D
  Eigen::MatrixXd actions() const;      // n x U
  Eigen::MatrixXd next_states() const;  // n x D
  // Distinct episode ids in order of appearance, and the id after the last (0 when empty).
  std::vector<std::int64_t> episode_ids() const;
  std::int64_t next_episode_id() const { return rows_.empty() ? 0 : rows_.back().episode + 1; }

 private:
  Eigen::Index state_dim_;
  Eigen::Index action_dim_;
  std::vector<Transition> rows_;
};

}  // namespace safepilco::envs

#endif  // SAFEPILCO_ENVS_DATASET_H_
