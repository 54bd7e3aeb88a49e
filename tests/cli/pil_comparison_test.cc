// The verdict of `safepilco pil` (exit 0 or 10): device against host, episode by episode and
// step by step, on synthetic reports. Gate interventions must agree in count and in the steps
// where they happen, not only in the returns.
#include "safepilco/cli/pil_comparison.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

namespace safepilco::cli {
namespace {

constexpr double kEpsilon = 0.05;

// An episode of `steps` steps with action 0.5 and the gate intervening at `intervened`.
EvalEpisode episode(int steps, double episode_return, const std::vector<int>& intervened = {}) {
  EvalEpisode e;
  e.episode_return = episode_return;
  e.steps = steps;
  for (int t = 0; t < steps; ++t) {
    EvalStep step;
    step.state = {0.0f};
    step.action = {0.5f};
    for (const int i : intervened) step.intervened = step.intervened || i == t;
    e.interventions += step.intervened ? 1 : 0;
    e.trace.push_back(step);
  }
  return e;
}

EvalReport report(std::vector<EvalEpisode> episodes) {
  EvalReport r;
  for (EvalEpisode& e : episodes) {
    r.interventions += e.interventions;
    r.episodes.push_back(std::move(e));
  }
  return r;
}

TEST(PilComparison, SameRunsAgreeAndFloat32NoiseIsTolerated) {
  const EvalReport host = report({episode(10, -5.0, {3, 4}), episode(10, -6.0)});
  EvalReport device = host;
  device.episodes[0].episode_return = -5.0 * (1 + 1e-4);  // within 1e-3 relative
  device.episodes[1].trace[7].action[0] += 1e-5f;         // within 1e-4
  const PilComparison c = compare_device_with_host(host, device, kEpsilon);
  EXPECT_TRUE(c.agree());
  EXPECT_EQ(c.disagreement(host, device), "");
  EXPECT_EQ(c.episodes[1].first_action_difference, -1);
  EXPECT_EQ(c.episodes[0].first_difference, -1);
}

TEST(PilComparison, InterventionsAtOtherStepsDisagreeEvenWithTheSameReturnsAndCount) {
  const EvalReport host = report({episode(10, -5.0), episode(10, -5.0, {2, 6})});
  const EvalReport device = report({episode(10, -5.0), episode(10, -5.0, {2, 7})});  // same count, other step
  const PilComparison c = compare_device_with_host(host, device, kEpsilon);
  EXPECT_FALSE(c.agree());
  EXPECT_TRUE(c.episodes[0].agree());
  EXPECT_TRUE(c.episodes[1].returns_agree);
  EXPECT_FALSE(c.episodes[1].interventions_agree);
  EXPECT_EQ(c.episodes[1].first_intervention_difference, 6);
  EXPECT_FALSE(c.episodes[1].device_intervened_there);
  EXPECT_EQ(c.episodes[1].first_difference, 6);
  EXPECT_EQ(c.disagreement(host, device),
            "episode 1: gate interventions differ (host 2, device 2), first at step 6, where the host's gate "
            "intervened and the device's did not; first differing step 6");
}

TEST(PilComparison, AnInterventionOnlyTheDeviceMadeNamesItsStep) {
  const EvalReport host = report({episode(10, -5.0)});
  const EvalReport device = report({episode(10, -5.0, {4})});
  const PilComparison c = compare_device_with_host(host, device, kEpsilon);
  EXPECT_FALSE(c.agree());
  EXPECT_EQ(c.disagreement(host, device),
            "episode 0: gate interventions differ (host 0, device 1), first at step 4, where the device's gate "
            "intervened and the host's did not; first differing step 4");
}

TEST(PilComparison, CountsFromTheFirmwareMustMatchTheSteps) {
  const EvalReport host = report({episode(10, -5.0, {1})});
  EvalReport device = host;
  device.episodes[0].interventions = 2;  // the firmware counted one more than the steps show
  const PilComparison c = compare_device_with_host(host, device, kEpsilon);
  EXPECT_FALSE(c.agree());
  EXPECT_EQ(c.episodes[0].first_intervention_difference, -1);
  EXPECT_EQ(c.disagreement(host, device), "episode 0: gate interventions differ (host 1, device 2)");
}

TEST(PilComparison, ReturnsActionsAndLengths) {
  const EvalReport host = report({episode(10, -5.0)});
  EvalReport device = host;
  device.episodes[0].episode_return = -5.1;
  device.episodes[0].trace[3].action[0] = 0.6f;
  PilComparison c = compare_device_with_host(host, device, kEpsilon);
  EXPECT_FALSE(c.agree());
  EXPECT_TRUE(c.episodes[0].interventions_agree);
  EXPECT_EQ(c.episodes[0].first_action_difference, 3);
  const std::string message = c.disagreement(host, device);
  EXPECT_EQ(
      message.rfind("episode 0: returns differ beyond the float32 tolerance (1e-03 relative): host -5, device -5.1; "
                    "first differing step 3 (actions differ by 1.000e-01",
                    0),
      0u)
      << message;

  const EvalReport shorter = report({episode(7, -5.0)});
  c = compare_device_with_host(host, shorter, kEpsilon);
  EXPECT_FALSE(c.agree());
  EXPECT_EQ(c.episodes[0].first_difference, 7);
  EXPECT_EQ(c.disagreement(host, shorter),
            "episode 0: lengths differ: host 10 steps, device 7; first differing step 7");

  const EvalReport one_more = report({episode(10, -5.0), episode(10, -5.0)});
  EXPECT_FALSE(compare_device_with_host(host, one_more, kEpsilon).agree());
  EXPECT_EQ(compare_device_with_host(host, one_more, kEpsilon).disagreement(host, one_more),
            "the host ran 1 episodes, the device 2");
}

// The predictive gate judged the policy's action at the threshold and the two sides decided
// differently: the loops diverge from that step (other returns, other interventions later), so
// the episode is compared up to it and reported, not failed. The same flip with a risk clearly
// away from epsilon on either side is a disagreement.
TEST(PilComparison, ADecisionTippedAtTheThresholdEndsTheComparisonThere) {
  EvalReport host = report({episode(10, -5.0, {1}), episode(10, -6.0)});
  EvalReport device = report({episode(10, -9.0, {1, 4, 5, 6}), episode(10, -6.0)});
  host.episodes[0].trace[4].predicted_risk = 0.05f + 2e-6f;  // the host's gate let it pass
  device.episodes[0].trace[4].predicted_risk = 0.05f + 5e-6f;
  const PilComparison tipped = compare_device_with_host(host, device, kEpsilon);
  EXPECT_TRUE(tipped.agree()) << tipped.disagreement(host, device);
  EXPECT_EQ(tipped.episodes[0].tipped_step, 4);
  EXPECT_FLOAT_EQ(tipped.episodes[0].device_risk, 0.05f + 5e-6f);
  EXPECT_EQ(tipped.episodes[1].tipped_step, -1);

  // A difference before the tipped step still counts.
  device.episodes[0].trace[2].action[0] = 0.9f;
  EXPECT_FALSE(compare_device_with_host(host, device, kEpsilon).agree());
  device.episodes[0].trace[2].action[0] = 0.5f;
  // Away from the threshold: a real difference.
  device.episodes[0].trace[4].predicted_risk = 0.06f;
  const PilComparison real = compare_device_with_host(host, device, kEpsilon);
  EXPECT_FALSE(real.agree());
  EXPECT_EQ(real.episodes[0].tipped_step, -1);
  EXPECT_EQ(real.episodes[0].first_intervention_difference, 4);
  // Not judged on one side (NaN): a real difference too.
  device.episodes[0].trace[4].predicted_risk = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(compare_device_with_host(host, device, kEpsilon).agree());
}

}  // namespace
}  // namespace safepilco::cli
