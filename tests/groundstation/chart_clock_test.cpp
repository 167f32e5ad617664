// ChartClock: the origin is the first stamp, the newest only moves forward, and a stamp more
// than 1 s behind the newest is a restart.
#include <gtest/gtest.h>

#include "charts/chart_clock.h"

namespace vireo::gstest {
namespace {

using gscharts::ChartClock;

TEST(ChartClock, OriginNewestAndRestart) {
  ChartClock c;
  EXPECT_FALSE(c.started());
  EXPECT_FALSE(c.restartsAt(0));
  c.accept(5'000'000'000);
  EXPECT_TRUE(c.started());
  EXPECT_DOUBLE_EQ(c.seconds(6'500'000'000), 1.5);
  c.accept(8'000'000'000);
  c.accept(7'500'000'000);  // late, but within 1 s: the newest stays
  EXPECT_DOUBLE_EQ(c.newestSeconds(), 3.0);
  EXPECT_DOUBLE_EQ(c.seconds(4'000'000'000), -1.0);
  EXPECT_FALSE(c.restartsAt(7'000'000'000));  // exactly 1 s back is not a restart
  EXPECT_TRUE(c.restartsAt(6'999'999'999));
  c.reset();
  EXPECT_FALSE(c.started());
  c.accept(100);
  EXPECT_DOUBLE_EQ(c.seconds(100), 0.0);
}

}  // namespace
}  // namespace vireo::gstest
