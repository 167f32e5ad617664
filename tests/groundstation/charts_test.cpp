// The charts: VehicleState becomes degrees and altitude, truth joins dashed when valid, the
// window trims, yaw crosses +-180 without a jump, and other estimators join as more lines.
#include <gtest/gtest.h>

#include <QLineSeries>
#include <QPen>
#include <QValueAxis>

#include <cmath>
#include <numbers>

#include "charts/charts_view.h"
#include "charts/rolling_series.h"
#include "in_process_agent.h"

namespace vireo::gstest {
namespace {

using gscharts::ChartsView;
using gscharts::Quantity;

constexpr double kDeg = 180.0 / std::numbers::pi;

TEST(ChartsView, PlotsOnboardAndTruthInDegreesAndMetres) {
  ChartsView charts;
  for (std::uint64_t n = 0; n < 40; ++n) charts.addVehicleState(InProcessAgent::state_at(n));
  charts.flush();
  EXPECT_EQ(charts.statesReceived(), 40u);
  const auto* roll = charts.chart(Quantity::roll_deg).series("onboard");
  ASSERT_NE(roll, nullptr);
  ASSERT_EQ(roll->points().size(), 40);
  EXPECT_NEAR(roll->points()[7].y(), 0.1 * kDeg, 1e-4);  // 5.7296 deg
  EXPECT_NEAR(roll->points()[7].x(), 0.35, 1e-12);       // seconds since the first state
  EXPECT_NEAR(charts.chart(Quantity::roll_deg).series("truth")->points()[7].y(), 0.12 * kDeg, 1e-4);
  EXPECT_NEAR(charts.chart(Quantity::pitch_deg).series("onboard")->points()[0].y(), -0.05 * kDeg,
              1e-4);
  // Altitude is -down: 12.5 m falling at 0.1 m/s; truth 12.0 m.
  const auto* alt = charts.chart(Quantity::altitude_m).series("onboard");
  EXPECT_NEAR(alt->points()[20].y(), 12.5 - 0.1 * 1.0, 1e-5);
  EXPECT_NEAR(charts.chart(Quantity::altitude_m).series("truth")->points()[20].y(), 12.0, 1e-6);

  // Qt Charts got the same points, in one batch, with the styles: onboard solid, truth dashed.
  QLineSeries* line = charts.chart(Quantity::roll_deg).lineSeries("onboard");
  ASSERT_EQ(line->count(), 40);
  EXPECT_EQ(line->at(39), roll->points()[39]);
  EXPECT_EQ(line->pen().style(), Qt::SolidLine);
  EXPECT_EQ(charts.chart(Quantity::roll_deg).lineSeries("truth")->pen().style(), Qt::DashLine);
  // The y axis holds both lines.
  const QValueAxis* y = charts.chart(Quantity::roll_deg).axisY();
  EXPECT_LT(y->min(), 0.1 * kDeg);
  EXPECT_GT(y->max(), 0.12 * kDeg);
}

TEST(ChartsView, LeavesOutTruthWhenTheSourceHasNone) {
  ChartsView charts;
  for (std::uint64_t n = 0; n < 10; ++n) {
    auto s = InProcessAgent::state_at(n);
    s.truth = {};  // valid = 0
    charts.addVehicleState(s);
  }
  charts.flush();
  EXPECT_EQ(charts.chart(Quantity::roll_deg).series("onboard")->points().size(), 10);
  EXPECT_EQ(charts.chart(Quantity::roll_deg).series("truth"), nullptr);
  EXPECT_EQ(charts.chart(Quantity::roll_deg).sources(), std::vector<QString>{"onboard"});
}

TEST(ChartsView, KeepsOnlyTheWindow) {
  ChartsView charts;
  charts.setWindowSeconds(60);
  // 80 s at 20 Hz: the first 20 s fall out.
  for (std::uint64_t n = 0; n <= 1600; ++n) charts.addVehicleState(InProcessAgent::state_at(n));
  charts.flush();
  const auto& pts = charts.chart(Quantity::pitch_deg).series("onboard")->points();
  ASSERT_FALSE(pts.isEmpty());
  EXPECT_NEAR(pts.front().x(), 20.0, 1e-9);
  EXPECT_NEAR(pts.back().x(), 80.0, 1e-9);
  EXPECT_EQ(pts.size(), 1201);
  EXPECT_EQ(charts.chart(Quantity::pitch_deg).lineSeries("onboard")->count(), 1201);
  EXPECT_DOUBLE_EQ(charts.chart(Quantity::pitch_deg).axisX()->min(), 20.0);
  EXPECT_DOUBLE_EQ(charts.chart(Quantity::pitch_deg).axisX()->max(), 80.0);
}

TEST(ChartsView, DrawsYawAcrossPlusMinus180WithoutAJump) {
  ChartsView charts;
  // 170 deg turning +40 deg/s for 5 s: wraps at 180 after 0.25 s and again later.
  for (std::uint64_t n = 0; n < 100; ++n) charts.addVehicleState(InProcessAgent::state_at(n));
  charts.flush();
  for (const char* source : {"onboard", "truth"}) {
    const auto& pts = charts.chart(Quantity::yaw_deg).series(source)->points();
    ASSERT_EQ(pts.size(), 100);
    for (int i = 1; i < pts.size(); ++i) {
      ASSERT_NEAR(pts[i].y() - pts[i - 1].y(), 2.0, 1e-3) << source << " at " << i;
    }
  }
  // Truth stays 1 deg ahead of onboard: both lines are on the same turn.
  const auto& onboard = charts.chart(Quantity::yaw_deg).series("onboard")->points();
  const auto& truth = charts.chart(Quantity::yaw_deg).series("truth")->points();
  EXPECT_NEAR(truth[50].y() - onboard[50].y(), 1.0, 1e-3);
}

TEST(RollingSeries, UnwrapsAndStartsNewLinesOnTheReferenceTurn) {
  EXPECT_DOUBLE_EQ(gscharts::unwrap_deg(179, -179), 181);
  EXPECT_DOUBLE_EQ(gscharts::unwrap_deg(-170, 175), -185);
  EXPECT_DOUBLE_EQ(gscharts::unwrap_deg(725, 10), 730);
  gscharts::RollingSeries s(true);
  s.append(0, 170, 540.0);  // another line is at 540: start there
  EXPECT_DOUBLE_EQ(s.points().back().y(), 530);
  s.append(0.1, -175);
  EXPECT_DOUBLE_EQ(s.points().back().y(), 545);
  s.append(0.05, 0);  // older than the last point: dropped
  EXPECT_EQ(s.points().size(), 2);
}

TEST(ChartsView, TakesOtherEstimatorsAsMoreLinesAndRestartsWithTheSource) {
  ChartsView charts;
  for (std::uint64_t n = 0; n < 40; ++n) {
    const auto s = InProcessAgent::state_at(n);
    charts.addVehicleState(s);
    charts.addSample(Quantity::roll_deg, "vision", s.stamp_ns, 6.0);
  }
  charts.flush();
  const auto& roll = charts.chart(Quantity::roll_deg);
  EXPECT_EQ(roll.sources(), (std::vector<QString>{"onboard", "truth", "vision"}));
  EXPECT_EQ(roll.series("vision")->points().size(), 40);
  EXPECT_DOUBLE_EQ(roll.series("vision")->points()[3].y(), 6.0);
  EXPECT_EQ(roll.lineSeries("vision")->pen().color(), gscharts::series_style("vision").colour);
  EXPECT_EQ(charts.chart(Quantity::pitch_deg).series("vision"), nullptr);

  // The source starts again from 0 s (a new agent): the charts start again too.
  charts.addVehicleState(InProcessAgent::state_at(0));
  charts.flush();
  EXPECT_EQ(charts.chart(Quantity::roll_deg).series("onboard")->points().size(), 1);
  EXPECT_EQ(charts.chart(Quantity::roll_deg).series("vision")->points().size(), 0);
  EXPECT_EQ(charts.chart(Quantity::roll_deg).lineSeries("vision")->count(), 0);
}

}  // namespace
}  // namespace vireo::gstest
