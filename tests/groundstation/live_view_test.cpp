// The live picture and the charts end to end against the in-process agent: thumbnails arrive
// with their size and rate, go stale when the agent stops, bad transfers are counted and do not
// replace the picture, the thumbnail controls command the agent, and VehicleState fills the
// charts with the values the agent sent.
#include <gtest/gtest.h>

#include <QComboBox>
#include <QSignalSpy>

#include <cmath>

#include <memory>
#include <numbers>

#include "app/event_log.h"
#include "app/link_panel.h"
#include "app/main_window.h"
#include "charts/charts_view.h"
#include "in_process_agent.h"
#include "link/command_report.h"
#include "link/link_worker.h"
#include "live/live_panel.h"
#include "live/thumbnail_controls.h"
#include "live/thumbnail_view.h"
#include "test_files.h"
#include "wait.h"

namespace vireo::gstest {
namespace {

using gslive::VideoStatus;
using Status = gslink::CommandReport::Status;

struct Connected {
  explicit Connected(InProcessAgentOptions options = {}) {
    EXPECT_TRUE(files.ok()) << files.error().toStdString();
    agent = std::make_unique<InProcessAgent>(files.key(), 0, std::move(options));
    window.resize(1200, 800);
    window.show();
    EXPECT_EQ(
        window.connectToAgent(QStringLiteral("127.0.0.1:%1").arg(agent->port()), files.keyFile()),
        QString());
  }
  gslive::ThumbnailView& view() { return *window.livePanel()->view(); }
  gslive::ThumbnailControls& controls() { return *window.livePanel()->controls(); }
  std::string log() { return window.eventLog()->toPlainText().toStdString(); }

  TestFiles files;
  std::unique_ptr<InProcessAgent> agent;
  gsapp::MainWindow window;
};

TEST(LiveView, ShowsThumbnailsWithTheirSizeAndRateThenGoesStaleWhenTheAgentStops) {
  Connected c;
  EXPECT_EQ(c.view().status(), VideoStatus::none);
  EXPECT_EQ(c.view().overlayText(), "no video");
  ASSERT_TRUE(wait_until([&] { return c.view().hasFrame(); }, 5000)) << c.log();
  const auto& frame = c.view().frame();
  EXPECT_EQ(frame.info.camera, "cam_omni");
  EXPECT_EQ(frame.image.size(), QSize(320, 240));
  EXPECT_EQ(frame.info.full_width, 640);
  EXPECT_EQ(frame.info.full_height, 480);
  EXPECT_EQ(frame.info.encode_us, 2000u);
  // The picture decoded: top-left quadrant red, bottom-right white (JPEG: near, not exact).
  const QColor tl = frame.image.pixelColor(40, 30), br = frame.image.pixelColor(280, 210);
  EXPECT_GT(tl.red(), 180);
  EXPECT_LT(tl.green(), 80);
  EXPECT_GT(br.blue(), 220);
  EXPECT_GT(br.green(), 220);

  // 2.5 s of a 10 Hz stream: ~10 Hz measured over the last 2 s (+-2.5: a sanitizer build with
  // another agent test beside it delivers in bursts).
  pump_for(2500);
  EXPECT_NEAR(c.view().rateHz(), 10.0, 2.5);
  EXPECT_GE(c.view().framesShown(), 20u);
  // Live, with a fresh picture (right after one lands: a loaded machine may just have paused).
  EXPECT_TRUE(wait_until(
      [&] { return c.view().status() == VideoStatus::live && c.view().ageMs() < 500; }, 2000))
      << "status " << static_cast<int>(c.view().status()) << ", age " << c.view().ageMs() << " ms";
  const QString text = c.view().overlayText();
  EXPECT_TRUE(text.startsWith("cam_omni 640x480 (320x240) | ")) << text.toStdString();
  EXPECT_TRUE(text.contains(" fps | age ")) << text.toStdString();
  EXPECT_GE(c.view().ageMs(), 2.0);  // at least encode_us

  // The picture fills the view with its aspect; the mapping lands on the frame's full pixels.
  const gslive::FrameMapping m = c.view().mapping();
  ASSERT_TRUE(m.valid());
  EXPECT_NEAR(m.imageRect().width() / m.imageRect().height(), 4.0 / 3.0, 1e-9);
  EXPECT_EQ(m.toFrame(m.imageRect().bottomRight()), QPointF(640, 480));

  c.agent.reset();
  ASSERT_TRUE(wait_until([&] { return c.view().status() == VideoStatus::stale; }, 1500));
  EXPECT_TRUE(c.view().overlayText().endsWith("| stale")) << c.view().overlayText().toStdString();
  ASSERT_TRUE(wait_until([&] { return c.view().status() == VideoStatus::very_stale; }, 3000));
  EXPECT_TRUE(c.view().overlayText().endsWith("| very stale"));
  EXPECT_GT(c.view().ageMs(), 2000);
  // The last picture stays on screen (greyed by its label), it is not blanked.
  EXPECT_TRUE(c.view().hasFrame());
}

TEST(LiveView, CountsACorruptThumbnailAndKeepsThePicture) {
  Connected c;
  ASSERT_TRUE(wait_until([&] { return c.view().framesShown() >= 3; }, 5000)) << c.log();
  protocol::SetThumbnails off;
  off.rate_hz = 0;
  c.agent->setThumbnails(off);
  pump_for(300);  // whatever was in flight arrives
  const std::uint64_t shown = c.view().framesShown();
  const std::uint64_t sequence = c.view().frame().info.frame_sequence;
  const QImage image = c.view().frame().image;
  QSignalSpy dropped(c.window.linkWorker(), &gslink::LinkWorker::thumbnailDropped);

  c.agent->sendCorruptThumbnail(InProcessAgent::Corruption::bad_header);
  c.agent->sendCorruptThumbnail(InProcessAgent::Corruption::bad_jpeg);
  ASSERT_TRUE(wait_until([&] { return c.window.linkWorker()->thumbnailsDropped() == 2; }, 3000))
      << c.log();
  ASSERT_EQ(dropped.count(), 2);
  EXPECT_EQ(dropped[0][0].toString(), "thumbnail: jpeg_bytes 3000 but 2000 follow");
  EXPECT_EQ(dropped[1][0].toString(), "thumbnail: the JPEG does not decode");
  EXPECT_TRUE(c.window.eventLog()->contains(
      "dropped: thumbnail: jpeg_bytes 3000 but 2000 follow (1 dropped so far)"))
      << c.log();
  pump_for(200);
  EXPECT_EQ(c.view().framesShown(), shown);
  EXPECT_EQ(c.view().frame().info.frame_sequence, sequence);
  EXPECT_EQ(c.view().frame().image, image);
}

TEST(LiveView, CameraBoxListsTheAgentsCamerasAndCommandsTheAgent) {
  Connected c;
  QComboBox* cameras = c.controls().cameraBox();
  ASSERT_TRUE(wait_until([&] { return cameras->count() == 2; }, 5000)) << c.log();
  EXPECT_EQ(cameras->itemText(0), "cam_omni");
  EXPECT_EQ(cameras->itemText(1), "cam_left");
  EXPECT_EQ(cameras->currentText(), "cam_omni");  // what the agent streams
  EXPECT_EQ(c.controls().widthBox()->currentText(), "320 px");
  ASSERT_TRUE(wait_until([&] { return c.view().hasFrame(); }, 3000));

  // The operator picks cam_left.
  cameras->setCurrentIndex(1);
  emit cameras->activated(1);
  EXPECT_EQ(c.view().camera(), "cam_left");
  EXPECT_FALSE(c.view().hasFrame() && c.view().frame().info.camera != "cam_left");
  ASSERT_TRUE(
      wait_until([&] { return c.window.lastCommandReport().status == Status::applied; }, 5000))
      << c.log();
  ASSERT_EQ(c.agent->thumbnailCommands().size(), 1u);
  const protocol::SetThumbnails body = c.agent->thumbnailCommands()[0];
  EXPECT_EQ(body.camera, "cam_left");
  EXPECT_EQ(body.max_width, 320);
  EXPECT_EQ(body.quality, 70);
  EXPECT_FLOAT_EQ(body.rate_hz, 10);
  EXPECT_TRUE(c.window.eventLog()->contains(
      "> command set_thumbnails cam_left 320 px q70 10 Hz requested"));
  EXPECT_TRUE(c.window.eventLog()->contains("set_thumbnails cam_left 320 px q70 10 Hz: applied"))
      << c.log();
  // cam_left is 320x240 at full resolution: its thumbnails come at that size.
  ASSERT_TRUE(wait_until([&] { return c.view().hasFrame(); }, 3000));
  EXPECT_EQ(c.view().frame().info.camera, "cam_left");
  EXPECT_EQ(c.view().frame().info.full_width, 320);
  EXPECT_EQ(c.view().frame().image.size(), QSize(320, 240));

  // "full" on the width box asks for the camera's own width.
  QComboBox* width = c.controls().widthBox();
  const int full = width->findText("full");
  cameras->setCurrentIndex(0);
  width->setCurrentIndex(full);
  emit width->activated(full);
  ASSERT_TRUE(wait_until([&] { return c.agent->thumbnailCommands().size() == 2; }, 5000));
  EXPECT_EQ(c.agent->thumbnailCommands()[1].camera, "cam_omni");
  EXPECT_EQ(c.agent->thumbnailCommands()[1].max_width, 640);
  ASSERT_TRUE(wait_until(
      [&] { return c.view().hasFrame() && c.view().frame().image.size() == QSize(640, 480); },
      5000));

  // An unknown camera is rejected with the agent's reason, in the log.
  protocol::SetThumbnails bad;
  bad.camera = "cam_x";
  c.window.requestThumbnails(bad);
  ASSERT_TRUE(
      wait_until([&] { return c.window.lastCommandReport().status == Status::rejected; }, 5000))
      << c.log();
  EXPECT_EQ(c.window.lastCommandReport().reason,
            "set_thumbnails: camera 'cam_x' unknown (cam_omni, cam_left)");
  EXPECT_TRUE(c.window.eventLog()->contains(
      "set_thumbnails cam_x 320 px q70 10 Hz: rejected (1 attempt): set_thumbnails: camera "
      "'cam_x' unknown (cam_omni, cam_left)"))
      << c.log();
}

TEST(LiveView, VehicleStateFillsTheChartsWithTheAgentsValues) {
  Connected c;
  auto& charts = *c.window.chartsView();
  ASSERT_TRUE(wait_until([&] { return charts.statesReceived() >= 20; }, 5000)) << c.log();
  charts.flush();
  const auto* roll = charts.chart(gscharts::Quantity::roll_deg).series("onboard");
  ASSERT_NE(roll, nullptr);
  ASSERT_GE(roll->points().size(), 20);
  // Each point is the agent's state_at(n): find n from the time, compare the value.
  constexpr double kDeg = 180.0 / std::numbers::pi;
  for (const QPointF& p : roll->points()) EXPECT_NEAR(p.y(), 0.1 * kDeg, 1e-4);
  // Altitude 12.5 m - 0.1 m/s * t. The first state heard may not be the agent's first (the
  // link comes up meanwhile), so the chart's origin is that state's time t0: recover it from the
  // first point, then every point must follow the agent's line.
  const auto* alt = charts.chart(gscharts::Quantity::altitude_m).series("onboard");
  EXPECT_DOUBLE_EQ(alt->points().front().x(), 0.0);
  const double t0_s = (12.5 - alt->points().front().y()) / 0.1;
  EXPECT_GE(t0_s, -1e-3);
  EXPECT_NEAR(std::remainder(t0_s, 0.05), 0.0, 1e-3);  // a whole number of 50 ms states
  for (const QPointF& p : alt->points()) EXPECT_NEAR(p.y(), 12.5 - 0.1 * (t0_s + p.x()), 1e-4);
  EXPECT_NEAR(charts.chart(gscharts::Quantity::altitude_m).series("truth")->points().back().y(),
              12.0, 1e-6);
  EXPECT_NE(charts.chart(gscharts::Quantity::yaw_deg).series("truth"), nullptr);
}

}  // namespace
}  // namespace vireo::gstest
