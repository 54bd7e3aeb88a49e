// How the per-step safe probabilities combine over the horizon (docs/algorithm.md §1-2):
// predicted risk = 1 - prod_{t=0}^{H} q(x_t). The model here predicts the random walk with drift
//   x_{t+1} = x_t + c + w_t,  w_t ~ N(0, v),  x_0 ~ N(m_0, S_0)
// exactly: a GP whose posterior weights beta and iK are zero predicts Delta ~ N(c, sigma_f^2)
// whatever its input (target_offset = c, sigma_f^2 = v), uncorrelated with x. Moment matching is
// then exact (m_t = m_0 + t c, S_t = S_0 + t v), so q_t = Phi((b - m_t) / sqrt(S_t)) in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "safepilco/envs/random.h"
#include "safepilco/learn/gaussian.h"
#include "safepilco/learn/initial_risk.h"
#include "safepilco/learn/objective.h"
#include "trainer_support.h"

namespace safepilco::learn {
namespace {

// kBound is exact in float32, the precision of the safe set.
constexpr double kM0 = 0.0, kS0 = 0.04, kDrift = 0.02, kStepVariance = 0.004, kBound = 0.375;
constexpr int kHorizon = 8;

// latent_variance is sigma_f^2, noise_variance sigma_n^2 of the one output.
core::GpPosterior random_walk_model(double latent_variance = kStepVariance, double noise_variance = 1e-6) {
  core::GpPosterior gp;
  gp.inputs = Eigen::MatrixXd::Zero(1, 2);  // one (state, action) point; its weight is zero
  gp.hyp = Eigen::MatrixXd(4, 1);
  gp.hyp << 0.0, 0.0, 0.5 * std::log(latent_variance), 0.5 * std::log(noise_variance);
  gp.beta = Eigen::MatrixXd::Zero(1, 1);
  gp.iK = {Eigen::MatrixXd::Zero(1, 1)};
  gp.target_offset = Eigen::VectorXd::Constant(1, kDrift);
  return gp;
}

double step_safe_probability(int t) {
  return normal_cdf((kBound - (kM0 + t * kDrift)) / std::sqrt(kS0 + t * kStepVariance));
}

class HorizonRisk : public ::testing::Test {
 protected:
  HorizonRisk()
      : model_(random_walk_model()),
        controller_([] {
          envs::Rng rng(1);
          return LinearController::reference_init(1, Eigen::VectorXd::Constant(1, 1.0), rng);
        }()),
        reward_(make_planning_reward(reward_spec(), 1)) {}

  static RewardSpec reward_spec() {
    RewardSpec r;
    r.target = Eigen::VectorXd::Zero(1);
    r.weights = Eigen::MatrixXd::Identity(1, 1);
    return r;
  }
  static SafeSet at_most_bound() {
    SafeSet set;
    set.count = 1;
    set.clauses[0].count = 1;
    set.clauses[0].literals[0] = testing::literal(0, Relation::kAtMost, 0, static_cast<float>(kBound));
    return set;
  }
  Prediction predict(PlanningObjective& objective) { return objective.evaluate(controller_.params(), false); }
  PlanningObjective objective() { return objective_for(model_, core::PredictionNoise::kLatent); }
  PlanningObjective objective_for(const core::GpPosterior& model, core::PredictionNoise noise) {
    return PlanningObjective(model, controller_, *reward_, make_safe_region(at_most_bound(), 1), {initial_state()},
                             kHorizon, /*safe=*/true, noise);
  }
  static InitialState initial_state() {
    return {Eigen::VectorXd::Constant(1, kM0), Eigen::MatrixXd::Constant(1, 1, kS0)};
  }

  core::GpPosterior model_;
  LinearController controller_;
  std::unique_ptr<core::StateCost> reward_;
};

TEST_F(HorizonRisk, ThePredictionIsTheExactRandomWalk) {
  PlanningObjective o = objective();
  predict(o);
  for (int t = 0; t <= kHorizon; ++t) {
    EXPECT_NEAR(o.rollout().mean(t)(0), kM0 + t * kDrift, 1e-12) << "t = " << t;
    EXPECT_NEAR(o.rollout().covariance(t)(0, 0), kS0 + t * kStepVariance, 1e-12) << "t = " << t;
  }
}

// The product of q_t over exactly t = 0..H: not a sum or a max of the per-step risks, and not the
// ranges 0..H-1 (the Python reference's) or 1..H. The values are chosen so that every one of
// these alternatives differs from the product by more than 0.009 (1..H: 0.0105).
TEST_F(HorizonRisk, RiskIsOneMinusTheProductOverSteps0ToH) {
  PlanningObjective o = objective();
  const Prediction p = predict(o);
  ASSERT_EQ(p.step_safe_probability.size(), static_cast<std::size_t>(kHorizon + 1));
  std::vector<double> q;
  for (int t = 0; t <= kHorizon; ++t) {
    q.push_back(step_safe_probability(t));
    EXPECT_NEAR(p.step_safe_probability[static_cast<std::size_t>(t)], q.back(), 1e-12) << "t = " << t;
  }
  const auto product = [](auto first, auto last) { return std::accumulate(first, last, 1.0, std::multiplies<>()); };
  const double expected = 1.0 - product(q.begin(), q.end());
  EXPECT_NEAR(p.risk, expected, 1e-12);
  EXPECT_NEAR(p.safe_probability, 1.0 - expected, 1e-12);

  double sum = 0.0, max = 0.0;
  for (const double qt : q) {
    sum += 1.0 - qt;
    max = std::max(max, 1.0 - qt);
  }
  for (const double alternative :
       {sum, max, 1.0 - product(q.begin(), q.end() - 1), 1.0 - product(q.begin() + 1, q.end())})
    EXPECT_GT(std::abs(alternative - expected), 0.009) << alternative;

  // Step 0 is the initial distribution itself, the factor no policy changes (initial_risk.h).
  EXPECT_NEAR(1.0 - p.step_safe_probability[0],
              initial_risk(make_safe_region(at_most_bound(), 1), initial_state()).risk, 1e-15);
}

// Against sampled trajectories of the same linear-Gaussian plant. Every marginal is exact, so
// each q_t matches its sampled frequency; the joint does not. The product treats the steps as
// independent, but x_s and x_t share x_0 and w_0..w_{min(s,t)-1}: Cov(x_s, x_t) = S_0 + min(s,t) v > 0.
// For positively correlated Gaussians the lower-orthant events {x_t <= b} are positively
// dependent (Slepian's inequality): P(all x_t <= b) >= prod_t P(x_t <= b). So the true risk is
// at most the planned one: the product over-states the risk (conservative), here by far
// (planned 0.665, sampled about 0.25). It is still at least the largest single-step risk.
TEST_F(HorizonRisk, ProductOverStatesTheRiskOfCorrelatedSteps) {
  PlanningObjective o = objective();
  const Prediction p = predict(o);
  envs::Rng rng(2024);
  const int samples = 200000;
  int unsafe = 0;
  std::vector<int> unsafe_at(kHorizon + 1, 0);
  for (int i = 0; i < samples; ++i) {
    double x = kM0 + std::sqrt(kS0) * rng.normal();
    bool violated = false;
    for (int t = 0; t <= kHorizon; ++t) {
      if (t > 0) x += kDrift + std::sqrt(kStepVariance) * rng.normal();
      const bool out = x > kBound;
      unsafe_at[static_cast<std::size_t>(t)] += out;
      violated = violated || out;
    }
    unsafe += violated;
  }
  const auto se = [&](double f) { return std::sqrt(f * (1.0 - f) / samples); };
  double max_step_risk = 0.0;
  for (int t = 0; t <= kHorizon; ++t) {
    const double f = static_cast<double>(unsafe_at[static_cast<std::size_t>(t)]) / samples;
    EXPECT_NEAR(f, 1.0 - p.step_safe_probability[static_cast<std::size_t>(t)], 5.0 * se(f)) << "t = " << t;
    max_step_risk = std::max(max_step_risk, 1.0 - p.step_safe_probability[static_cast<std::size_t>(t)]);
  }
  const double sampled = static_cast<double>(unsafe) / samples;
  EXPECT_LT(sampled + 0.2, p.risk) << "sampled " << sampled << " +- " << se(sampled);  // margin >> 5 standard errors
  EXPECT_GT(sampled, max_step_risk - 5.0 * se(sampled));
}

// The same plant seen by a model that is sure of the drift (sigma_f^2 ~ 0) and has measured the
// step noise as its noise variance (sigma_n^2 = v), as a GP fitted to this plant's data would.
// PILCO's latent propagation plans S_t = S_0: the noise never enters, so every step's risk is
// under-stated against the plant (the step marginals checked against samples above), the
// over-confidence that let BAS policies sit at the bound. With the noise in the prediction the
// planned marginals are the plant's again, S_t = S_0 + t v.
TEST_F(HorizonRisk, PredictionWithNoiseCoversTheProcessNoiseTheModelMeasured) {
  const core::GpPosterior sure_of_the_drift = random_walk_model(1e-12, kStepVariance);
  PlanningObjective latent = objective_for(sure_of_the_drift, core::PredictionNoise::kLatent);
  PlanningObjective noisy = objective_for(sure_of_the_drift, core::PredictionNoise::kWithNoise);
  const Prediction pl = predict(latent), pn = predict(noisy);
  for (int t = 0; t <= kHorizon; ++t) {
    const auto ut = static_cast<std::size_t>(t);
    EXPECT_NEAR(noisy.rollout().covariance(t)(0, 0), kS0 + t * kStepVariance, 1e-10) << "t = " << t;
    EXPECT_NEAR(pn.step_safe_probability[ut], step_safe_probability(t), 1e-9) << "t = " << t;
    EXPECT_NEAR(latent.rollout().covariance(t)(0, 0), kS0, 1e-10) << "t = " << t;
  }
  EXPECT_LT(1.0 - pl.step_safe_probability.back(), 1.0 - step_safe_probability(kHorizon) - 0.05);
  EXPECT_LT(pl.risk, pn.risk - 0.1);
  PlanningObjective exact = objective();
  EXPECT_NEAR(pn.risk, predict(exact).risk, 1e-9);  // same marginals, same risk
}

}  // namespace
}  // namespace safepilco::learn
