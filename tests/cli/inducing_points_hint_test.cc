// When the progress output suggests a sparse model.
#include "safepilco/cli/inducing_points_hint.h"

#include <gtest/gtest.h>

#include <cmath>

namespace safepilco::cli {
namespace {

TEST(InducingPointsHint, OnlyForASlowFullGpWithManyMorePointsThanTheSuggestedM) {
  const auto hint = inducing_points_hint(1200, 0, 1.5);
  ASSERT_TRUE(hint);
  EXPECT_NE(hint->find("1200 data points"), std::string::npos) << *hint;
  EXPECT_NE(hint->find("inducing_points = 200"), std::string::npos) << *hint;
  EXPECT_NE(hint->find("--set model.inducing_points=200"), std::string::npos) << *hint;
  EXPECT_FALSE(inducing_points_hint(1200, 200, 1.5)) << "already sparse";
  EXPECT_FALSE(inducing_points_hint(300, 0, 1.5)) << "a sparse model of 200 points would not pay";
  EXPECT_FALSE(inducing_points_hint(1200, 0, 0.1)) << "fast enough";
  EXPECT_FALSE(inducing_points_hint(1200, 0, std::nan(""))) << "no timing";
  EXPECT_FALSE(inducing_points_hint(1200, 0, -1.0));
  EXPECT_TRUE(inducing_points_hint(2 * kSuggestedInducingPoints, 0, 0.5)) << "the thresholds are inclusive";
}

}  // namespace
}  // namespace safepilco::cli
