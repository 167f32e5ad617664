// Hidden panels: while hidden, a panel's timer only trims its buffers (nothing reaches Qt Charts),
// and once shown it draws exactly what a panel that was visible all along draws: the same points in
// every line, the same axes, the same tables and status line. Also: the charts' nice y range is
// the one QValueAxis::applyNiceNumbers() gives.
#include <gtest/gtest.h>

#include <QLabel>
#include <QLineSeries>
#include <QTest>
#include <QValueAxis>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "attitude/attitude_panel.h"
#include "charts/charts_view.h"
#include "charts/time_chart.h"
#include "stereo/stereo_panel.h"
#include "synthetic_telemetry.h"
#include "tracking/tracking_panel.h"

namespace vireo::gstest {
namespace {

namespace syn = synthetic;

constexpr double kWindowS = 5;
constexpr double kFeedS = 12;
constexpr int kChunks = 4;
// Longer than the panels' 250 ms flush period: at least one timer tick after every chunk.
constexpr int kTickWaitMs = 400;

/// Feeds both panels the same [0, kFeedS) of source time in kChunks chunks, with the panels'
/// timers running between chunks. `feed(panel_index, t_s, n)` is called at each 1/60 s step n.
void feed_in_chunks(const std::function<void(double, int)>& feed) {
  const int steps = static_cast<int>(kFeedS * 60);
  for (int chunk = 0; chunk < kChunks; ++chunk) {
    for (int n = chunk * steps / kChunks; n < (chunk + 1) * steps / kChunks; ++n) feed(n / 60.0, n);
    QTest::qWait(kTickWaitMs);
  }
}

/// Every line of `hidden` held back from Qt Charts, and its buffer trimmed to the window.
void expect_held_and_trimmed(const gscharts::TimeChart& hidden, double newest_s) {
  ASSERT_FALSE(hidden.sources().empty());
  for (const QString& source : hidden.sources()) {
    EXPECT_EQ(hidden.lineSeries(source)->count(), 0) << source.toStdString();
    const auto& points = hidden.series(source)->points();
    ASSERT_FALSE(points.isEmpty()) << source.toStdString();
    EXPECT_GE(points.front().x(), newest_s - kWindowS - 1e-9) << source.toStdString();
  }
}

/// The same lines with the same points, and the same axes.
void expect_same_chart(const gscharts::TimeChart& shown_late, const gscharts::TimeChart& always,
                       qsizetype min_points) {
  ASSERT_EQ(shown_late.sources(), always.sources());
  for (const QString& source : always.sources()) {
    const QList<QPointF> expected = always.lineSeries(source)->points();
    EXPECT_GE(expected.size(), min_points) << source.toStdString();
    EXPECT_EQ(shown_late.lineSeries(source)->points(), expected) << source.toStdString();
  }
  EXPECT_DOUBLE_EQ(shown_late.axisX()->min(), always.axisX()->min());
  EXPECT_DOUBLE_EQ(shown_late.axisX()->max(), always.axisX()->max());
  EXPECT_DOUBLE_EQ(shown_late.axisY()->min(), always.axisY()->min());
  EXPECT_DOUBLE_EQ(shown_late.axisY()->max(), always.axisY()->max());
  EXPECT_EQ(shown_late.axisY()->tickCount(), always.axisY()->tickCount());
}

template <class Panel>
void show_both_then_hide_one(Panel& always, Panel& late) {
  for (Panel* p : {&always, &late}) {
    p->setWindowSeconds(kWindowS);
    p->resize(480, 900);
    p->show();
  }
  late.hide();
  ASSERT_TRUE(always.isVisible());
  ASSERT_FALSE(late.isVisible());
}

TEST(PanelVisibility, ChartsViewShownLateDrawsWhatAVisibleOneDraws) {
  gscharts::ChartsView always, late;
  show_both_then_hide_one(always, late);
  feed_in_chunks([&](double t, int n) {
    if (n % 3 != 0) return;  // 20 Hz
    always.addVehicleState(syn::vehicle_state(t));
    late.addVehicleState(syn::vehicle_state(t));
  });
  const double newest = late.chartTime(syn::stamp_ns((kFeedS * 60 - 3) / 60.0));
  for (int q = 0; q < gscharts::kQuantities; ++q) {
    expect_held_and_trimmed(late.chart(static_cast<gscharts::Quantity>(q)), newest);
  }
  always.flush();
  late.show();
  for (int q = 0; q < gscharts::kQuantities; ++q) {
    const auto quantity = static_cast<gscharts::Quantity>(q);
    // 5 s at 20 Hz, both ends in.
    expect_same_chart(late.chart(quantity), always.chart(quantity), 101);
  }
}

TEST(PanelVisibility, AttitudePanelShownLateDrawsWhatAVisibleOneDraws) {
  gsattitude::AttitudePanel always, late;
  show_both_then_hide_one(always, late);
  feed_in_chunks([&](double t, int n) {
    for (gsattitude::AttitudePanel* p : {&always, &late}) {
      if (n % 3 == 0) p->addVehicleState(syn::vehicle_state(t));  // 20 Hz
      if (n % 4 == 0) p->addEstimate(syn::attitude(t));           // 15 Hz
    }
  });
  const double newest = late.chartTime(syn::stamp_ns((kFeedS * 60 - 3) / 60.0));
  for (int a = 0; a < gsattitude::kAxes; ++a) {
    expect_held_and_trimmed(late.chart(static_cast<gsattitude::Axis>(a)), newest);
  }
  always.flush();
  late.show();
  for (int a = 0; a < gsattitude::kAxes; ++a) {
    const auto axis = static_cast<gsattitude::Axis>(a);
    expect_same_chart(late.chart(axis), always.chart(axis), 60);
    const auto& e = always.table().axes[a];
    const auto& l = late.table().axes[a];
    ASSERT_TRUE(e.vs_onboard && l.vs_onboard && e.vs_truth && l.vs_truth);
    EXPECT_EQ(l.vs_onboard->samples, e.vs_onboard->samples);
    EXPECT_GT(e.vs_onboard->samples, 60u);
    EXPECT_DOUBLE_EQ(l.vs_onboard->rmse, e.vs_onboard->rmse);
    EXPECT_DOUBLE_EQ(l.vs_truth->bias, e.vs_truth->bias);
  }
  EXPECT_EQ(late.table().frames, always.table().frames);
  EXPECT_EQ(late.validityLabel()->text(), always.validityLabel()->text());
}

TEST(PanelVisibility, StereoPanelShownLateDrawsWhatAVisibleOneDraws) {
  gsstereo::StereoPanel always, late;
  show_both_then_hide_one(always, late);
  feed_in_chunks([&](double t, int n) {
    for (gsstereo::StereoPanel* p : {&always, &late}) {
      if (n % 3 == 0) p->addVehicleState(syn::vehicle_state(t));  // 20 Hz
      if (n % 4 == 0) p->addEstimate(syn::stereo(t));             // 15 Hz
    }
  });
  const double newest = late.chartTime(syn::stamp_ns((kFeedS * 60 - 3) / 60.0));
  for (int p = 0; p < gsstereo::kPlots; ++p) {
    expect_held_and_trimmed(late.chart(static_cast<gsstereo::Plot>(p)), newest);
  }
  always.flush();
  late.show();
  for (int p = 0; p < gsstereo::kPlots; ++p) {
    const auto plot = static_cast<gsstereo::Plot>(p);
    expect_same_chart(late.chart(plot), always.chart(plot), 70);
  }
  EXPECT_EQ(late.table().frames, always.table().frames);
  // The frames of the last 5 s before the newest stamp (a state's, at 717 / 60 s).
  std::size_t in_window = 0;
  for (int n = 0; n < kFeedS * 60; n += 4) in_window += n / 60.0 >= 717 / 60.0 - kWindowS ? 1 : 0;
  EXPECT_EQ(late.table().frames, in_window);
  ASSERT_TRUE(always.table().height_m.vs_truth && late.table().height_m.vs_truth);
  EXPECT_DOUBLE_EQ(late.table().height_m.vs_truth->rmse, always.table().height_m.vs_truth->rmse);
  EXPECT_NEAR(always.table().height_m.vs_truth->bias, 0.02, 1e-5);
}

TEST(PanelVisibility, TrackingPanelShownLateDrawsWhatAVisibleOneDraws) {
  gstracking::TrackingPanel always, late;
  show_both_then_hide_one(always, late);
  feed_in_chunks([&](double t, int n) {
    if (n % 2 != 0) return;  // 30 Hz
    always.addTrackingState(syn::tracking(t, n / 2));
    late.addTrackingState(syn::tracking(t, n / 2));
  });
  const double newest = late.chartTime(syn::stamp_ns((kFeedS * 60 - 2) / 60.0));
  for (int c = 0; c < gstracking::kTrackingCharts; ++c) {
    expect_held_and_trimmed(late.chart(static_cast<gstracking::TrackingChart>(c)), newest);
  }
  auto* late_status = late.findChild<QLabel*>(QStringLiteral("trackingStatus"));
  auto* always_status = always.findChild<QLabel*>(QStringLiteral("trackingStatus"));
  ASSERT_TRUE(late_status && always_status);
  EXPECT_EQ(late_status->text(), QStringLiteral("no tracking state yet"));  // waits while hidden
  EXPECT_EQ(late.statusText(), always.statusText());
  always.flush();
  late.show();
  for (int c = 0; c < gstracking::kTrackingCharts; ++c) {
    const auto chart = static_cast<gstracking::TrackingChart>(c);
    expect_same_chart(late.chart(chart), always.chart(chart), 150);  // 5 s at 30 Hz
  }
  EXPECT_TRUE(always_status->text().startsWith(QStringLiteral("tracking | ")));
  EXPECT_EQ(late_status->text(), always_status->text());
  EXPECT_EQ(late_status->palette().color(QPalette::WindowText),
            always_status->palette().color(QPalette::WindowText));
}

TEST(NiceRange, IsTheRangeAndTicksOfQValueAxisApplyNiceNumbers) {
  struct Case {
    double min, max;
    int ticks;
  };
  const std::vector<Case> cases = {{-1, 1, 5},        {-14.2, 28.4, 5}, {0.013, 0.094, 5},
                                   {9.93, 10.71, 7},  {-181, 179, 5},   {120.5, 121.5, 3},
                                   {-0.05, 0.05, 11}, {3, 1003, 5},     {-7.3, -2.1, 6}};
  for (const Case& c : cases) {
    QValueAxis axis;
    axis.setTickCount(c.ticks);
    axis.setRange(c.min, c.max);
    axis.applyNiceNumbers();
    const gscharts::NiceRange nice = gscharts::nice_range(c.min, c.max, c.ticks);
    EXPECT_DOUBLE_EQ(nice.min, axis.min()) << c.min << ".." << c.max;
    EXPECT_DOUBLE_EQ(nice.max, axis.max()) << c.min << ".." << c.max;
    EXPECT_EQ(nice.ticks, axis.tickCount()) << c.min << ".." << c.max;
  }
  // A known one: -14.2..28.4 with 5 ticks becomes -20..30 in steps of 10 (6 ticks).
  const gscharts::NiceRange n = gscharts::nice_range(-14.2, 28.4, 5);
  EXPECT_DOUBLE_EQ(n.min, -20);
  EXPECT_DOUBLE_EQ(n.max, 30);
  EXPECT_EQ(n.ticks, 6);
}

TEST(DecimateToColumns, KeepsTheEndsAndEachColumnsLowestAndHighestInOrder) {
  // 60 s at 20 Hz of a fast wiggle, drawn 150 px wide: 8 points per column.
  QList<QPointF> points;
  for (int n = 0; n <= 1200; ++n) {
    const double t = n / 20.0;
    points.append({t, std::sin(7 * t) + 0.01 * n});
  }
  const QList<QPointF> out = gscharts::decimate_to_columns(points, 0, 60, 150);
  EXPECT_LE(out.size(), 2 * 150 + 2);
  EXPECT_GE(out.size(), 150);
  EXPECT_EQ(out.front(), points.front());
  EXPECT_EQ(out.back(), points.back());
  for (qsizetype i = 1; i < out.size(); ++i) ASSERT_LT(out[i - 1].x(), out[i].x()) << i;
  // Each interior column's extremes are among the points kept.
  for (int column = 1; column < 149; ++column) {
    double lo = INFINITY, hi = -INFINITY;
    for (const QPointF& p : points) {
      if (static_cast<int>(std::floor(p.x() * 150 / 60)) != column) continue;
      lo = std::min(lo, p.y());
      hi = std::max(hi, p.y());
    }
    const auto kept = [&](double y) {
      return std::any_of(out.begin(), out.end(), [&](const QPointF& p) { return p.y() == y; });
    };
    EXPECT_TRUE(kept(lo)) << column;
    EXPECT_TRUE(kept(hi)) << column;
  }
  // At most 2 points per column: handed over as they are.
  EXPECT_EQ(gscharts::decimate_to_columns(points, 0, 60, 600), points);
  EXPECT_EQ(gscharts::decimate_to_columns(points, 0, 60, 0), points);
}

}  // namespace
}  // namespace vireo::gstest
