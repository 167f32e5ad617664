// Against the real vireo-agent with the simulator: the omni camera's thumbnails (320x240 of a
// 640x480 frame by default) show up in the live view, and VehicleState fills the charts with the
// simulated flight (manual scenario: 20 m up, roll doublets to +-25 deg).
#include <gtest/gtest.h>

#include <QComboBox>
#include <QLabel>

#include <cmath>

#include "agent_process.h"
#include "app/event_log.h"
#include "app/main_window.h"
#include "charts/charts_view.h"
#include "live/live_panel.h"
#include "live/thumbnail_controls.h"
#include "live/thumbnail_view.h"
#include "test_files.h"
#include "wait.h"

namespace vireo::gstest {
namespace {

TEST(RealAgentLive, SimThumbnailsAndVehicleStateReachTheViewAndTheCharts) {
  TestFiles files;
  ASSERT_TRUE(files.ok()) << files.error().toStdString();
  AgentProcess agent(files.keyFile(), {"--source", "sim", "--scenario", "manual"});
  ASSERT_NE(agent.port(), 0) << agent.output().toStdString();

  gsapp::MainWindow window;
  ASSERT_EQ(
      window.connectToAgent(QStringLiteral("127.0.0.1:%1").arg(agent.port()), files.keyFile()),
      QString());
  gslive::ThumbnailView& view = *window.livePanel()->view();
  ASSERT_TRUE(wait_until([&] { return view.hasFrame(); }, 15000))
      << window.eventLog()->toPlainText().toStdString() << "\n"
      << agent.output().toStdString();
  EXPECT_EQ(view.frame().info.camera, "cam_omni");
  EXPECT_EQ(view.frame().image.size(), QSize(320, 240));
  EXPECT_EQ(view.frame().info.width, 320);
  EXPECT_EQ(view.frame().info.full_width, 640);
  EXPECT_EQ(view.frame().info.full_height, 480);
  // The first thumbnail may come before the first health that lists the cameras.
  QComboBox* cameras = window.livePanel()->controls()->cameraBox();
  ASSERT_TRUE(wait_until([&] { return cameras->count() > 0; }, 3000));
  EXPECT_EQ(cameras->findText("cam_omni"), 0) << "the agent's cameras, omni first";
  EXPECT_GE(cameras->findText("cam_left"), 1);

  // The agent's black box shows beside our recording (its RecordingStatus, with every health).
  ASSERT_TRUE(wait_until(
      [&] { return window.agentLogLabel()->text().startsWith(QStringLiteral("agent logging ")); },
      3000))
      << window.agentLogLabel()->text().toStdString();

  auto& charts = *window.chartsView();
  ASSERT_TRUE(wait_until([&] { return charts.statesReceived() >= 30; }, 10000))
      << agent.output().toStdString();
  charts.flush();
  using gscharts::Quantity;
  const auto* alt = charts.chart(Quantity::altitude_m).series("onboard");
  const auto* alt_truth = charts.chart(Quantity::altitude_m).series("truth");
  const auto* roll = charts.chart(Quantity::roll_deg).series("onboard");
  const auto* roll_truth = charts.chart(Quantity::roll_deg).series("truth");
  ASSERT_TRUE(alt && alt_truth && roll && roll_truth);
  ASSERT_GE(alt->points().size(), 30);
  // States come at 20 Hz of wall time, so 0.05 s of source time apart while the source keeps
  // real time, and less when a loaded (or sanitizer-built) simulator falls behind it; never more.
  const double span_s = alt->points().back().x() - alt->points().front().x();
  const double spacing_s = span_s / static_cast<double>(alt->points().size() - 1);
  EXPECT_GT(spacing_s, 0.005);
  EXPECT_LT(spacing_s, 0.07);
  for (const QPointF& p : alt->points()) {
    EXPECT_GT(p.y(), 15.0);  // the manual flight holds about 20 m
    EXPECT_LT(p.y(), 25.0);
  }
  for (const QPointF& p : roll->points()) EXPECT_LT(std::abs(p.y()), 40.0);
  // The onboard EKF follows the truth closely in the simulator.
  EXPECT_NEAR(alt->points().back().y(), alt_truth->points().back().y(), 2.0);
  EXPECT_NEAR(roll->points().back().y(), roll_truth->points().back().y(), 5.0);

  // The strip's request reaches the agent: cam_left at 160 px is applied and streamed.
  protocol::SetThumbnails left;
  left.camera = "cam_left";
  left.max_width = 160;
  window.requestThumbnails(left);
  ASSERT_TRUE(wait_until(
      [&] {
        return view.hasFrame() && view.frame().info.camera == "cam_left" &&
               view.frame().image.width() == 160;
      },
      10000))
      << window.eventLog()->toPlainText().toStdString();
  EXPECT_TRUE(window.eventLog()->contains("set_thumbnails cam_left 160 px q70 10 Hz: applied"))
      << window.eventLog()->toPlainText().toStdString();
  EXPECT_EQ(window.livePanel()->controls()->cameraBox()->currentText(), "cam_left");
}

}  // namespace
}  // namespace vireo::gstest
