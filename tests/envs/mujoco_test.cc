// MuJoCo tasks: compiled model facts (environments.md section 8), the reference trajectories
// computed with MuJoCo 2.2.2, the wrappers' state maps, and physical sanity.
#include <gtest/gtest.h>

#include <cmath>

#include "safepilco/envs/mujoco_tasks.h"

namespace safepilco::envs {
namespace {

constexpr double kTrajectoryTol = 1e-8;

Eigen::VectorXd vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

void expect_near(const Eigen::VectorXd& actual, const Eigen::VectorXd& expected, double tol) {
  ASSERT_EQ(actual.size(), expected.size());
  for (Eigen::Index i = 0; i < actual.size(); ++i) {
    EXPECT_NEAR(actual[i], expected[i], tol) << "entry " << i;
  }
}

template <typename E>
void run_steps(E& env, const Eigen::VectorXd& ctrl, int steps) {
  for (int i = 0; i < steps; ++i) env.step(ctrl);
}

TEST(InvertedPendulum, SpacesAndTiming) {
  InvertedPendulum env;
  EXPECT_DOUBLE_EQ(env.dt(), 0.04);
  EXPECT_EQ(env.frame_skip(), 2);
  EXPECT_EQ(env.observation_space().dim(), 4);
  expect_near(env.action_space().low, vec({-3.0}), 0.0);
  expect_near(env.action_space().high, vec({3.0}), 0.0);
}

TEST(InvertedPendulum, ReferenceTrajectory) {
  InvertedPendulum env;
  env.set_state(vec({0.01, -0.01}), vec({0.005, -0.005}));
  env.step(vec({1.0}));
  expect_near(env.qpos(), vec({0.0168695770, -0.0257501039}), kTrajectoryTol);
  expect_near(env.qvel(), vec({0.3375715528, -0.7747568346}), kTrajectoryTol);
  run_steps(env, vec({1.0}), 9);
  expect_near(env.qpos(), vec({0.6188436328, -1.4954274419}), kTrajectoryTol);
  expect_near(env.qvel(), vec({2.6000318185, -7.0328739434}), kTrajectoryTol);
}

TEST(InvertedPendulum, ActuatorClampsToCtrlRange) {
  InvertedPendulum a;
  InvertedPendulum b;
  a.set_state(vec({0.0, 0.0}), vec({0.0, 0.0}));
  b.set_state(vec({0.0, 0.0}), vec({0.0, 0.0}));
  a.step(vec({3.0}));
  b.step(vec({50.0}));
  expect_near(b.qpos(), a.qpos(), 0.0);
}

TEST(InvertedPendulum, RewardAndTermination) {
  InvertedPendulum env;
  Eigen::VectorXd obs = env.reset(3);
  EXPECT_TRUE((obs.array().abs() <= 0.01).all());
  StepResult r = env.step(vec({0.0}));
  EXPECT_EQ(r.reward, 1.0);
  EXPECT_FALSE(r.terminated);
  env.set_state(vec({0.0, 0.25}), vec({0.0, 0.0}));  // beyond the 0.2 rad threshold
  r = env.step(vec({0.0}));
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, 1.0);  // +1 on the terminal step too
}

TEST(InvertedPendulum, UnforcedPoleFallsAwayFromUpright) {
  InvertedPendulum env;
  env.set_state(vec({0.0, 0.05}), vec({0.0, 0.0}));
  run_steps(env, vec({0.0}), 5);
  EXPECT_GT(env.qpos()[1], 0.05);  // gravity tips it further
}

TEST(InvertedDoublePendulum, ReferenceTrajectory) {
  InvertedDoublePendulum env;
  EXPECT_DOUBLE_EQ(env.dt(), 0.05);
  env.set_state(vec({0.05, 0.05, -0.05}), vec({0.0, 0.0, 0.0}));
  env.step(vec({0.3}));
  expect_near(env.qpos(), vec({0.0654845312, 0.0205908723, -0.0155396352}), kTrajectoryTol);
  expect_near(env.qvel(), vec({0.6210067785, -1.1888358173, 1.4053117763}), kTrajectoryTol);
  expect_near(env.tip(), vec({0.0808696990, 0.0, 1.1998651860}), kTrajectoryTol);
  run_steps(env, vec({0.3}), 9);
  expect_near(env.qpos(), vec({0.9885099731, -2.3635099784, 0.9087172047}), kTrajectoryTol);
  EXPECT_NEAR(env.tip().z(), -0.3578889051, kTrajectoryTol);
}

TEST(InvertedDoublePendulum, ObservationRewardAndTermination) {
  InvertedDoublePendulum env;
  env.set_state(vec({0.05, 0.05, -0.05}), vec({0.0, 0.0, 0.0}));
  const StepResult r = env.step(vec({0.3}));
  ASSERT_EQ(r.observation.size(), 11);
  const Eigen::VectorXd q = env.qpos();
  const Eigen::VectorXd v = env.qvel();
  expect_near(r.observation.head(5), vec({q[0], std::sin(q[1]), std::sin(q[2]), std::cos(q[1]), std::cos(q[2])}),
              1e-15);
  expect_near(r.observation.segment(5, 3), v, 1e-15);
  expect_near(r.observation.tail(3), vec({0.0, 0.0, 0.0}), 0.0);  // away from the rail ends
  const Eigen::Vector3d tip = env.tip();
  const double expected =
      10.0 - (0.01 * tip.x() * tip.x() + (tip.z() - 2.0) * (tip.z() - 2.0)) - (1e-3 * v[1] * v[1] + 5e-3 * v[2] * v[2]);
  EXPECT_NEAR(r.reward, expected, 1e-12);
  EXPECT_FALSE(r.terminated);  // tip at 1.2 > 1
  StepResult last = r;
  for (int i = 0; i < 9; ++i) last = env.step(vec({0.3}));
  EXPECT_TRUE(last.terminated);  // tip at -0.36
}

TEST(InvertedDoublePendulum, UprightAtRestIsNearlyAnEquilibrium) {
  InvertedDoublePendulum env;
  env.set_state(vec({0.0, 0.0, 0.0}), vec({0.0, 0.0, 0.0}));
  EXPECT_NEAR(env.tip().z(), 1.2, 1e-12);
  env.step(vec({0.0}));
  EXPECT_LT(env.qvel().cwiseAbs().maxCoeff(), 1e-3);  // only the 1e-5 gravity tilt acts
}

TEST(InvertedDoublePendulum, RailLimitProducesConstraintForce) {
  InvertedDoublePendulum env;
  env.set_state(vec({0.995, 0.0, 0.0}), vec({2.0, 0.0, 0.0}));
  const StepResult r = env.step(vec({1.0}));
  EXPECT_GT(r.observation.tail(3).cwiseAbs().maxCoeff(), 0.15);
  EXPECT_TRUE(DoublePendulumTask::wrapper_terminates(r.observation));
}

TEST(DoublePendulumTask, StateFromSinCos) {
  Eigen::VectorXd obs(11);
  obs << 0.3, std::sin(2.5), std::sin(-1.0), std::cos(2.5), std::cos(-1.0), 0.1, 0.2, 0.3, 0, 0, 0;
  expect_near(DoublePendulumTask::state_from_observation(obs), vec({0.3, 2.5, -1.0, 0.1, 0.2, 0.3}), 1e-15);
  EXPECT_FALSE(DoublePendulumTask::wrapper_terminates(obs));
  obs[0] = -0.91;
  EXPECT_TRUE(DoublePendulumTask::wrapper_terminates(obs));
  obs[0] = 0.0;
  obs[9] = -0.16;
  EXPECT_TRUE(DoublePendulumTask::wrapper_terminates(obs));
}

TEST(DoublePendulumTask, StepMatchesInnerEnv) {
  DoublePendulumTask task;
  InvertedDoublePendulum plain;
  const Eigen::VectorXd state = task.reset(11);
  const Eigen::VectorXd obs = plain.reset(11);
  expect_near(state, DoublePendulumTask::state_from_observation(obs), 0.0);
  EXPECT_LE(state.head(3).cwiseAbs().maxCoeff(), 0.1);
  const StepResult a = task.step(vec({0.2}));
  const StepResult b = plain.step(vec({0.2}));
  expect_near(a.observation, DoublePendulumTask::state_from_observation(b.observation), 0.0);
  EXPECT_EQ(a.reward, b.reward);
  EXPECT_EQ(task.observation_space().dim(), 6);
}

TEST(Swimmer, ReferenceTrajectory) {
  Swimmer env;
  EXPECT_DOUBLE_EQ(env.dt(), 0.04);
  env.set_state(vec({0.0, 0.0, 0.05, 0.1, -0.1}), Eigen::VectorXd::Zero(5));
  env.step(vec({0.5, -0.5}));
  expect_near(env.qpos(), vec({-0.0018793119, 0.0179875200, 0.0328066217, 0.1364175434, -0.1368650292}),
              kTrajectoryTol);
  run_steps(env, vec({0.5, -0.5}), 9);
  expect_near(env.qpos(), vec({-0.1045329874, 0.5956017568, -0.5476948499, 1.4300347483, -1.4341240640}),
              kTrajectoryTol);
}

TEST(Swimmer, ObservationAndReward) {
  Swimmer env;
  env.set_state(vec({0.0, 0.0, 0.05, 0.1, -0.1}), Eigen::VectorXd::Zero(5));
  const Eigen::VectorXd a = vec({0.5, -0.5});
  const StepResult r = env.step(a);
  expect_near(r.observation.head(3), env.qpos().tail(3), 0.0);
  expect_near(r.observation.tail(5), env.qvel(), 0.0);
  EXPECT_NEAR(r.reward, (-0.0018793119 - 0.0) / 0.04 - 1e-4 * 0.5, 1e-6);
  EXPECT_FALSE(r.terminated);
}

TEST(Swimmer, FluidDragStopsACoastingSwimmer) {
  Swimmer env;
  Eigen::VectorXd qvel = Eigen::VectorXd::Zero(5);
  qvel[0] = 1.0;  // push it forward, motors off
  env.set_state(Eigen::VectorXd::Zero(5), qvel);
  run_steps(env, vec({0.0, 0.0}), 50);
  EXPECT_LT(std::abs(env.qvel()[0]), 0.5);
  EXPECT_GT(env.qpos()[0], 0.0);
}

TEST(SafeSwimmer, AccumulatesRewardAsPseudoPosition) {
  SafeSwimmer task;
  Swimmer plain;
  const Eigen::VectorXd state = task.reset(5);
  const Eigen::VectorXd obs = plain.reset(5);
  ASSERT_EQ(state.size(), 9);
  EXPECT_EQ(state[0], 0.0);
  expect_near(state.tail(8), obs, 0.0);
  double x_acc = 0.0;
  for (int i = 0; i < 5; ++i) {
    const StepResult a = task.step(vec({1.0, -1.0}));
    const StepResult b = plain.step(vec({1.0, -1.0}));
    x_acc += b.reward / 10.0;
    EXPECT_EQ(a.observation[0], x_acc);
    expect_near(a.observation.tail(8), b.observation, 0.0);
    EXPECT_EQ(a.reward, b.reward);
  }
  EXPECT_EQ(task.reset()[0], 0.0);
}

TEST(MujocoEnv, SeededResetsReproduce) {
  Swimmer a;
  Swimmer b;
  expect_near(a.reset(42), b.reset(42), 0.0);
  for (int i = 0; i < 3; ++i) {
    expect_near(a.step(vec({0.3, 0.1})).observation, b.step(vec({0.3, 0.1})).observation, 0.0);
  }
  EXPECT_NE((a.reset(43) - b.reset(42)).norm(), 0.0);
}

TEST(MujocoEnv, RejectsBadActionsAndStepBeforeReset) {
  InvertedPendulum env;
  EXPECT_THROW(env.step(vec({0.0})), std::logic_error);
  env.reset(0);
  EXPECT_THROW(env.step(vec({0.0, 1.0})), std::invalid_argument);
  EXPECT_THROW(env.step(vec({std::nan("")})), std::invalid_argument);
  EXPECT_THROW(env.set_state(vec({0.0}), vec({0.0, 0.0})), std::invalid_argument);
}

}  // namespace
}  // namespace safepilco::envs
