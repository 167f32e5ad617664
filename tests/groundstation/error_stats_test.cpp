// error_stats: estimate against an interpolated reference over the visible window, with
// dropouts and the reference's ends skipped rather than extrapolated.
#include <gtest/gtest.h>

#include <cmath>

#include "charts/error_stats.h"

namespace vireo::gstest {
namespace {

using gscharts::error_stats;
using gscharts::RollingSeries;

TEST(ErrorStats, BiasRmseAndMaxAgainstTheInterpolatedReference) {
  RollingSeries reference, estimate;
  for (int i = 0; i <= 10; ++i) reference.append(i * 0.1, 2.0 * i * 0.1);  // ref(t) = 2t
  // Estimates between reference points: errors +0.1, -0.1, +0.3 (ref interpolated linearly).
  estimate.append(0.05, 0.1 + 0.1);
  estimate.append(0.25, 0.5 - 0.1);
  estimate.append(0.55, 1.1 + 0.3);
  const auto s = error_stats(estimate, reference, 0.0);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->samples, 3u);
  EXPECT_NEAR(s->bias, 0.1, 1e-12);
  EXPECT_NEAR(s->mse, (0.01 + 0.01 + 0.09) / 3, 1e-12);
  EXPECT_NEAR(s->rmse, std::sqrt(0.11 / 3), 1e-12);
  EXPECT_NEAR(s->max_abs, 0.3, 1e-12);
  // Only the window from t = 0.2 on.
  const auto late = error_stats(estimate, reference, 0.2);
  ASSERT_TRUE(late);
  EXPECT_EQ(late->samples, 2u);
  EXPECT_NEAR(late->bias, 0.1, 1e-12);
}

TEST(ErrorStats, SkipsDropoutsAndTimesOutsideTheReference) {
  RollingSeries reference, estimate;
  reference.append(0.0, 0.0);
  reference.append(0.1, 0.0);
  reference.append(2.0, 0.0);  // a 1.9 s dropout before this point
  reference.append(2.1, 0.0);
  estimate.append(-0.5, 9.0);  // before the reference: skipped
  estimate.append(0.05, 1.0);
  estimate.append(1.0, 9.0);  // inside the dropout: skipped
  estimate.append(2.05, -1.0);
  estimate.append(3.0, 9.0);  // after the reference: skipped
  const auto s = error_stats(estimate, reference, -10.0, 0.5);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->samples, 2u);
  EXPECT_NEAR(s->bias, 0.0, 1e-12);
  EXPECT_NEAR(s->rmse, 1.0, 1e-12);
}

TEST(ErrorStats, AnglesAWholeTurnApartCompareAsNear) {
  RollingSeries reference(true), estimate(true);
  reference.append(0.0, 179.0);
  reference.append(1.0, 179.0);
  estimate.append(0.5, -180.0 + 0.5);  // 180.5 deg: 1.5 deg past the reference
  const auto s = error_stats(estimate, reference, 0.0, 2.0, true);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->bias, 1.5, 1e-9);
}

TEST(ErrorStats, NothingToCompareIsNullopt) {
  RollingSeries reference, estimate;
  EXPECT_FALSE(error_stats(estimate, reference, 0.0));
  reference.append(0.0, 1.0);
  reference.append(1.0, 1.0);
  EXPECT_FALSE(error_stats(estimate, reference, 0.0));
  estimate.append(5.0, 1.0);
  EXPECT_FALSE(error_stats(estimate, reference, 0.0));
}

}  // namespace
}  // namespace vireo::gstest
