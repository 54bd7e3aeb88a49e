// TransitionDataset: matrices for GP fitting and its input checks.
#include "safepilco/envs/dataset.h"

#include <gtest/gtest.h>

#include <cmath>

namespace safepilco::envs {
namespace {

TransitionDataset sample() {
  TransitionDataset data(2, 1);
  data.add(0, Eigen::Vector2d(1.0, 2.0), Eigen::VectorXd::Constant(1, 0.5), Eigen::Vector2d(1.5, 2.5));
  data.add(0, Eigen::Vector2d(1.5, 2.5), Eigen::VectorXd::Constant(1, -0.5), Eigen::Vector2d(1.0, 3.0));
  data.add(2, Eigen::Vector2d(0.0, 0.0), Eigen::VectorXd::Constant(1, 1.0), Eigen::Vector2d(0.1, 0.2));
  return data;
}

TEST(TransitionDataset, MatricesForTheGp) {
  const TransitionDataset data = sample();
  ASSERT_EQ(data.size(), 3);
  Eigen::MatrixXd inputs(3, 3);
  inputs << 1.0, 2.0, 0.5, 1.5, 2.5, -0.5, 0.0, 0.0, 1.0;
  Eigen::MatrixXd targets(3, 2);
  targets << 0.5, 0.5, -0.5, 0.5, 0.1, 0.2;
  EXPECT_EQ(data.inputs(), inputs);
  EXPECT_EQ(data.targets(), targets);
  EXPECT_EQ(data.states().col(1), Eigen::Vector3d(2.0, 2.5, 0.0));
  EXPECT_EQ(data.actions().col(0), Eigen::Vector3d(0.5, -0.5, 1.0));
  EXPECT_EQ(data.next_states().row(2), Eigen::RowVector2d(0.1, 0.2));
  EXPECT_EQ(data.episode_ids(), (std::vector<std::int64_t>{0, 2}));
  EXPECT_EQ(data.next_episode_id(), 3);
}

TEST(TransitionDataset, RejectsBadTransitions) {
  TransitionDataset data = sample();
  const Eigen::Vector2d x(0.0, 0.0);
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(1);
  EXPECT_THROW(data.add(1, x, u, x), std::invalid_argument);  // episode goes back
  EXPECT_THROW(data.add(-1, x, u, x), std::invalid_argument);
  EXPECT_THROW(data.add(3, Eigen::Vector3d::Zero(), u, x), std::invalid_argument);
  EXPECT_THROW(data.add(3, x, Eigen::VectorXd::Zero(2), x), std::invalid_argument);
  EXPECT_THROW(data.add(3, x, u, Eigen::Vector2d(NAN, 0.0)), std::invalid_argument);
  EXPECT_THROW(data.add(3, x, Eigen::VectorXd::Constant(1, INFINITY), x), std::invalid_argument);
  EXPECT_EQ(data.size(), 3);  // nothing half-added
  EXPECT_THROW(TransitionDataset(0, 1), std::invalid_argument);
}

TEST(TransitionDataset, Append) {
  TransitionDataset data = sample();
  TransitionDataset more(2, 1);
  more.add(3, Eigen::Vector2d(1.0, 1.0), Eigen::VectorXd::Zero(1), Eigen::Vector2d(1.0, 1.0));
  data.append(more);
  EXPECT_EQ(data.size(), 4);
  EXPECT_THROW(data.append(sample()), std::invalid_argument);  // episode 0 after 3
  EXPECT_THROW(data.append(TransitionDataset(3, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace safepilco::envs
