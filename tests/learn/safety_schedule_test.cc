#include "safepilco/learn/safety_schedule.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace safepilco::learn {
namespace {

TEST(SafetySchedule, BlocksAtOrAboveThresholdAndRaisesXi) {
  const SafetySchedule s;  // epsilon 0.05
  const SafetyDecision at = safety_check(0.05, 2.0, s);
  EXPECT_EQ(at.verdict, SafetyVerdict::kBlock);
  EXPECT_FALSE(at.allows_interaction());
  EXPECT_DOUBLE_EQ(at.next_xi, 3.0);
  EXPECT_EQ(safety_check(0.9, 2.0, s).verdict, SafetyVerdict::kBlock);
}

TEST(SafetySchedule, AcceptsBelowThresholdKeepingXi) {
  const SafetyDecision d = safety_check(0.02, 2.0, SafetySchedule{});
  EXPECT_EQ(d.verdict, SafetyVerdict::kAccept);
  EXPECT_TRUE(d.allows_interaction());
  EXPECT_DOUBLE_EQ(d.next_xi, 2.0);
  EXPECT_EQ(safety_check(0.0125, 2.0, SafetySchedule{}).verdict, SafetyVerdict::kAccept);  // = eps/4
}

TEST(SafetySchedule, RelaxesFarBelowThreshold) {
  const SafetyDecision d = safety_check(0.01, 2.0, SafetySchedule{});
  EXPECT_EQ(d.verdict, SafetyVerdict::kAcceptAndRelax);
  EXPECT_TRUE(d.allows_interaction());
  EXPECT_DOUBLE_EQ(d.next_xi, 1.5);
}

TEST(SafetySchedule, UnknownRiskBlocks) {
  EXPECT_EQ(safety_check(std::nan(""), 1.0, SafetySchedule{}).verdict, SafetyVerdict::kBlock);
}

TEST(SafetySchedule, RejectsInvalidSchedules) {
  SafetySchedule s;
  s.epsilon = 0.0;
  EXPECT_THROW(safety_check(0.1, 1.0, s), std::invalid_argument);
  s = {};
  s.increase = 1.0;
  EXPECT_THROW(safety_check(0.1, 1.0, s), std::invalid_argument);
  s = {};
  s.decrease = 0.0;
  EXPECT_THROW(safety_check(0.1, 1.0, s), std::invalid_argument);
  EXPECT_THROW(safety_check(0.1, -1.0, SafetySchedule{}), std::invalid_argument);
}

}  // namespace
}  // namespace safepilco::learn
