#include "safepilco/learn/policy_start.h"

#include <gtest/gtest.h>

#include <cmath>

namespace safepilco::learn {
namespace {

const double kNaN = std::nan("");

TEST(PolicyStart, TheLastPolicyUnlessAnExecutedOneIsStrictlyBetter) {
  EXPECT_EQ(best_start(5.0, {}), -1);
  EXPECT_EQ(best_start(5.0, {1.0, 4.0}), -1);
  EXPECT_EQ(best_start(5.0, {5.0}), -1);  // a tie keeps the last policy
  EXPECT_EQ(best_start(5.0, {1.0, 7.0, 6.0}), 1);
  EXPECT_EQ(best_start(-3.0, {-1.0, -1.0}), 0);  // the first of equal ones
}

TEST(PolicyStart, ANaNNeverWinsAndAnyNumberBeatsANaNLast) {
  EXPECT_EQ(best_start(5.0, {kNaN, 9.0}), 1);
  EXPECT_EQ(best_start(5.0, {kNaN}), -1);
  EXPECT_EQ(best_start(kNaN, {kNaN, -2.0, -1.0}), 2);
  EXPECT_EQ(best_start(kNaN, {kNaN}), -1);
  EXPECT_EQ(best_start(kNaN, {}), -1);
}

}  // namespace
}  // namespace safepilco::learn
