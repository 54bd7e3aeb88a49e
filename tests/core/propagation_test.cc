// One-step propagation, H-step rollout with arbitrary per-step adjoints, and the objective:
// reverse passes against finite differences; thread-count independence of the results.
#include "safepilco/core/propagation.h"

#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "problems.h"
#include "safepilco/core/gp_factorisation.h"
#include "safepilco/core/linear_policy_block.h"
#include "safepilco/core/objective.h"
#include "safepilco/core/rbf_policy_block.h"
#include "safepilco/core/rollout.h"
#include "safepilco/core/squashed_policy_block.h"

namespace safepilco::core::testing {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// A dynamics GP, a squashed policy and the plant structure that ties them together.
struct System {
  GpPosterior dynamics;
  std::unique_ptr<PolicyBlock> policy;
  PlantStructure plant;
};

// Reference convention: every state dim a delta, linear policy on the whole state.
System delta_system(envs::Rng& rng) {
  System s;
  const GpData g = random_gp_data(20, 4, 3, rng);  // 3 states + 1 control
  s.dynamics = full_gp_posterior(g.inputs, g.targets * 0.3, g.hyp);
  s.policy = std::make_unique<SquashedPolicyBlock>(
      std::make_unique<LinearPolicyBlock>(random_matrix(1, 3, rng, 0.5), random_matrix(1, 1, rng, 0.2)),
      VectorXd::Constant(1, 2.0));
  s.plant = PlantStructure::all_delta(3);
  return s;
}

// MATLAB features: an angle (gTrig), policy/GP on a subset of [x; trig], a non-delta state dim.
System cartpole_like_system(envs::Rng& rng) {
  System s;
  const GpData g = random_gp_data(25, 6, 4, rng);  // aug(dyni) (5) + 1 control
  s.dynamics = full_gp_posterior(g.inputs, g.targets * 0.3, g.hyp);
  s.policy = std::make_unique<SquashedPolicyBlock>(
      std::make_unique<RbfPolicyBlock>(random_matrix(6, 5, rng), random_matrix(6, 1, rng, 0.5),
                                       random_matrix(5, 1, rng, 0.2)),
      VectorXd::Constant(1, 3.0));
  s.plant.angi = {3};
  s.plant.poli = {0, 1, 2, 4, 5};
  s.plant.dyni = {0, 1, 2, 4, 5};
  s.plant.difi = {0, 1, 3};
  return s;
}

void check_step(System& sys, envs::Rng& rng, PredictionNoise noise = PredictionNoise::kLatent) {
  const Propagator prop(sys.dynamics, *sys.policy, sys.plant, noise);
  const Index D = prop.state_dim();
  const Point x{random_matrix(D, 1, rng, 0.3), random_spd(D, rng, 0.05), sys.policy->params()};
  const Forward f = [&](const Point& p) {
    sys.policy->set_params(p.p);
    VectorXd mn;
    MatrixXd sn;
    prop.forward(p.m, p.s, nullptr, &mn, &sn);
    return std::vector<MatrixXd>{mn, sn};
  };
  const Backward b = [&](const Point& p, const std::vector<MatrixXd>& w) {
    sys.policy->set_params(p.p);
    auto tape = prop.make_tape();
    VectorXd mn;
    MatrixXd sn;
    prop.forward(p.m, p.s, tape.get(), &mn, &sn);
    BlockGradient g{VectorXd::Zero(D), MatrixXd::Zero(D, D), VectorXd::Zero(p.p.size())};
    prop.backward(*tape, w[0], w[1], g.dm, g.ds, g.dp);
    return g;
  };
  expect_reverse_matches_fd(x, f, b, kAll);
}

TEST(Propagation, DeltaConventionReverseMatchesFiniteDifferences) {
  envs::Rng rng(51);
  System sys = delta_system(rng);
  check_step(sys, rng);
}

TEST(Propagation, AnglesSubsetsAndNonDeltaDimsReverseMatchesFiniteDifferences) {
  envs::Rng rng(52);
  System sys = cartpole_like_system(rng);
  check_step(sys, rng);
}

TEST(Propagation, NoisyPredictionReverseMatchesFiniteDifferences) {
  envs::Rng rng(54);
  System sys = cartpole_like_system(rng);
  check_step(sys, rng, PredictionNoise::kWithNoise);
}

// The noisy prediction is the latent one plus each output's sigma_n^2 on the diagonal, the mean
// unchanged, for delta and non-delta dimensions alike.
TEST(Propagation, NoisyPredictionAddsTheNoiseVarianceOfEachOutput) {
  envs::Rng rng(55);
  System sys = cartpole_like_system(rng);
  const Propagator latent(sys.dynamics, *sys.policy, sys.plant, PredictionNoise::kLatent);
  const Propagator noisy(sys.dynamics, *sys.policy, sys.plant, PredictionNoise::kWithNoise);
  const Index D = latent.state_dim();
  const VectorXd m = random_matrix(D, 1, rng, 0.3);
  const MatrixXd s = random_spd(D, rng, 0.05);
  VectorXd ml, mn;
  MatrixXd sl, sn;
  latent.forward(m, s, nullptr, &ml, &sl);
  noisy.forward(m, s, nullptr, &mn, &sn);
  const VectorXd sn2 = (2.0 * sys.dynamics.hyp.row(sys.dynamics.input_dim() + 1).transpose().array()).exp();
  ASSERT_GT(sn2.minCoeff(), 0.0);
  EXPECT_EQ((mn - ml).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT((sn - sl - MatrixXd(sn2.asDiagonal())).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(Propagation, RejectsInconsistentStructure) {
  envs::Rng rng(53);
  System sys = cartpole_like_system(rng);
  PlantStructure bad = sys.plant;
  bad.poli = {0, 1, 2};
  EXPECT_THROW(Propagator(sys.dynamics, *sys.policy, bad), std::invalid_argument);
  bad = sys.plant;
  bad.difi = {7};
  EXPECT_THROW(Propagator(sys.dynamics, *sys.policy, bad), std::invalid_argument);
  const Propagator prop(sys.dynamics, *sys.policy, sys.plant);
  VectorXd mn;
  MatrixXd sn;
  EXPECT_THROW(prop.forward(VectorXd::Zero(3), MatrixXd::Zero(3, 3), nullptr, &mn, &sn), std::invalid_argument);
}

// The learner's use: any objective of the marginals (m_t, S_t), t = 0..H, via per-step adjoints.
TEST(Rollout, PerStepAdjointsReverseMatchesFiniteDifferences) {
  envs::Rng rng(54);
  System sys = cartpole_like_system(rng);
  const Propagator prop(sys.dynamics, *sys.policy, sys.plant);
  const int H = 4;
  const Index D = prop.state_dim();
  Rollout rollout(prop);
  const Point x{random_matrix(D, 1, rng, 0.3), random_spd(D, rng, 0.05), sys.policy->params()};
  const Forward f = [&](const Point& p) {
    sys.policy->set_params(p.p);
    rollout.forward(p.m, p.s, H);
    std::vector<MatrixXd> out;
    for (int t = 0; t <= H; ++t) {
      out.push_back(rollout.mean(t));
      out.push_back(rollout.covariance(t));
    }
    return out;
  };
  const Backward b = [&](const Point& p, const std::vector<MatrixXd>& w) {
    sys.policy->set_params(p.p);
    rollout.forward(p.m, p.s, H);
    std::vector<VectorXd> dm;
    std::vector<MatrixXd> dS;
    for (int t = 0; t <= H; ++t) {
      dm.push_back(w[static_cast<size_t>(2 * t)]);
      dS.push_back(w[static_cast<size_t>(2 * t + 1)]);
    }
    dm[2] = VectorXd();  // an empty adjoint means zero
    dS[2] = MatrixXd();
    const RolloutGradient g = rollout.backward(dm, dS);
    return BlockGradient{g.dm0, g.dS0, g.dparams};
  };
  // Zero the weights that the backward pass treats as empty.
  const Forward f_masked = [&](const Point& p) {
    std::vector<MatrixXd> y = f(p);
    y[4].setZero();
    y[5].setZero();
    return y;
  };
  expect_reverse_matches_fd(x, f_masked, b, kAll, 1e-5, 2e-6);
}

void check_objective(ScoredSteps scored, double gamma, const StateCost& cost, unsigned seed) {
  envs::Rng rng(seed);
  System sys = delta_system(rng);
  const Propagator prop(sys.dynamics, *sys.policy, sys.plant);
  Objective obj(prop, cost, ObjectiveOptions{5, gamma, scored});
  const VectorXd m0 = random_matrix(3, 1, rng, 0.3);
  const MatrixXd S0 = random_spd(3, rng, 0.05);
  const Point x{m0, S0, sys.policy->params()};
  const Forward f = [&](const Point& p) {
    sys.policy->set_params(p.p);
    return std::vector<MatrixXd>{MatrixXd::Constant(1, 1, obj.evaluate(p.m, p.s, false).value)};
  };
  const Backward b = [&](const Point& p, const std::vector<MatrixXd>& w) {
    sys.policy->set_params(p.p);
    const ObjectiveValue v = obj.evaluate(p.m, p.s, true);
    return BlockGradient{VectorXd::Zero(3), MatrixXd::Zero(3, 3), w[0](0) * v.gradient};
  };
  expect_reverse_matches_fd(x, f, b, kParams);
  // The value with and without the gradient is the same number.
  sys.policy->set_params(x.p);
  EXPECT_EQ(obj.evaluate(m0, S0, false).value, obj.evaluate(m0, S0, true).value);
  EXPECT_EQ(obj.evaluate(m0, S0, false).step_mean.size(), 5u);
}

TEST(Objective, ReferenceConventionGradientMatchesFiniteDifferences) {
  check_objective(ScoredSteps::kReference, 1.0, ExponentialReward(MatrixXd::Identity(3, 3), VectorXd::Zero(3), false),
                  55);
}

TEST(Objective, MatlabConventionWithDiscountGradientMatchesFiniteDifferences) {
  check_objective(ScoredSteps::kMatlab, 0.9, SaturatingCost(MatrixXd::Identity(3, 3) * 2.0, VectorXd::Ones(3) * 0.1),
                  56);
}

TEST(Objective, ReferenceConventionScoresX0ToXHMinus1) {
  envs::Rng rng(57);
  System sys = delta_system(rng);
  const Propagator prop(sys.dynamics, *sys.policy, sys.plant);
  const ExponentialReward r(MatrixXd::Identity(3, 3), VectorXd::Zero(3), false);
  Objective obj(prop, r, ObjectiveOptions{3, 1.0, ScoredSteps::kReference});
  const VectorXd m0 = random_matrix(3, 1, rng, 0.3);
  const MatrixXd S0 = random_spd(3, rng, 0.05);
  const ObjectiveValue v = obj.evaluate(m0, S0, false);
  EXPECT_EQ(obj.rollout().steps(), 2);  // x_H is not needed
  double expected = 0.0;
  for (int t = 0; t < 3; ++t) expected += r.moments(obj.rollout().mean(t), obj.rollout().covariance(t)).mean;
  EXPECT_DOUBLE_EQ(v.value, expected);
}

// J alone keeps no tapes (no unit gradients in the pairs) and is the same bytes as J with
// dJ/dtheta; a reverse pass after such a forward pass is refused, not run on stale tapes.
// The cart-pole-like system with a dynamics GP of n points, the saturating cost's objective over
// `horizon` steps and a start distribution (m0, S0): the byte-identity tests' problem.
struct ObjectiveProblem {
  ObjectiveProblem(std::uint64_t seed, Index n, int horizon)
      : rng(seed),
        sys(with_dynamics_points(cartpole_like_system(rng), n, rng)),
        prop(sys.dynamics, *sys.policy, sys.plant),
        cost(MatrixXd::Identity(4, 4), VectorXd::Zero(4)),
        obj(prop, cost, ObjectiveOptions{horizon, 1.0, ScoredSteps::kMatlab}),
        m0(random_matrix(4, 1, rng, 0.3)),
        S0(random_spd(4, rng, 0.05)) {}

  static System with_dynamics_points(System s, Index n, envs::Rng& rng) {
    const GpData g = random_gp_data(n, 6, 4, rng);
    s.dynamics = full_gp_posterior(g.inputs, g.targets * 0.3, g.hyp);
    return s;
  }

  envs::Rng rng;
  System sys;
  const Propagator prop;
  const SaturatingCost cost;
  Objective obj;
  const VectorXd m0;
  const MatrixXd S0;
};

TEST(Objective, ValueWithoutGradientKeepsNoTapesAndIsTheSameBytes) {
  ObjectiveProblem problem(59, 40, 5);  // 40 points: several row blocks, mirrored diagonal pairs
  Objective& obj = problem.obj;
  const VectorXd& m0 = problem.m0;
  const MatrixXd& S0 = problem.S0;
  const ObjectiveValue with_gradient = obj.evaluate(m0, S0, true);
  EXPECT_TRUE(obj.rollout().taped());
  const ObjectiveValue value_only = obj.evaluate(m0, S0, false);
  EXPECT_FALSE(obj.rollout().taped());
  EXPECT_EQ(value_only.gradient.size(), 0);
  EXPECT_EQ(std::memcmp(&with_gradient.value, &value_only.value, sizeof(double)), 0);
  const int steps = obj.rollout().steps();
  const std::vector<VectorXd> dm(static_cast<size_t>(steps) + 1);
  const std::vector<MatrixXd> dS(static_cast<size_t>(steps) + 1);
  EXPECT_THROW(obj.rollout().backward(dm, dS), std::logic_error);
  const ObjectiveValue again = obj.evaluate(m0, S0, true);
  EXPECT_EQ(std::memcmp(with_gradient.gradient.data(), again.gradient.data(),
                        sizeof(double) * static_cast<size_t>(again.gradient.size())),
            0);
}

#ifdef _OPENMP
TEST(Objective, SameBytesWhateverTheThreadCount) {
  ObjectiveProblem problem(58, 120, 6);  // 120 points: large enough for the threaded path
  Objective& obj = problem.obj;
  const VectorXd& m0 = problem.m0;
  const MatrixXd& S0 = problem.S0;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const ObjectiveValue one = obj.evaluate(m0, S0, true);
  omp_set_num_threads(3);
  const ObjectiveValue three = obj.evaluate(m0, S0, true);
  omp_set_num_threads(saved);
  EXPECT_EQ(std::memcmp(&one.value, &three.value, sizeof(double)), 0);
  ASSERT_EQ(one.gradient.size(), three.gradient.size());
  EXPECT_EQ(std::memcmp(one.gradient.data(), three.gradient.data(),
                        sizeof(double) * static_cast<size_t>(one.gradient.size())),
            0);
}
#endif

}  // namespace
}  // namespace safepilco::core::testing
