// The tracking camera in the ground station: drag-to-select on the live picture (exact
// full-resolution boxes, the frame seen at press, refusals with reasons), the tracked-box overlay
// (pixels where the box is, coloured by state), the tracking dock's charts and heading switch,
// the commands they become, and the whole loop against the real vireo-agent (hover-static-target
// scenario).
#include <gtest/gtest.h>

#include <QLabel>
#include <QLineSeries>
#include <QPushButton>
#include <QSignalSpy>
#include <QTest>

#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "agent_process.h"
#include "charts/time_chart.h"
#include "link/command_report.h"
#include "link/link_worker.h"
#include "link/metatypes.h"
#include "live/thumbnail_view.h"
#include "protocol/codec.h"
#include "test_files.h"
#include "tracking/metatypes.h"
#include "tracking/selection.h"
#include "tracking/template_selector.h"
#include "tracking/tracking_commands.h"
#include "tracking/tracking_overlay.h"
#include "tracking/tracking_panel.h"
#include "tracking/tracking_state_ring.h"
#include "wait.h"

namespace vireo::gstest {
namespace {

using gstracking::TrackingChart;
using gstracking::TrackingPanel;

constexpr std::int64_t kFramePeriodNs = 33'333'333;  // cam_track at 30 Hz

// A 320x240 thumbnail (black) of a 640x480 frame of `camera`.
gslink::ThumbnailFrame thumbnail(const std::string& camera, std::uint64_t sequence) {
  gslink::ThumbnailFrame f;
  f.info.camera = camera;
  f.info.frame_sequence = sequence;
  f.info.stamp_ns = static_cast<std::int64_t>(sequence) * kFramePeriodNs;
  f.info.full_width = 640;
  f.info.full_height = 480;
  f.info.width = 320;
  f.info.height = 240;
  f.image = QImage(320, 240, QImage::Format_RGB32);
  f.image.fill(Qt::black);
  return f;
}

protocol::TrackingState state_for(std::uint64_t sequence, std::uint8_t state) {
  protocol::TrackingState s;
  s.frame_sequence = sequence;
  s.stamp_ns = static_cast<std::int64_t>(sequence) * kFramePeriodNs;
  s.state = state;
  return s;
}

// A view of 960x600 showing a 320x240 thumbnail of a 640x480 frame: drawn 800x600 at x = 80,
// 1.25 widget px per full-resolution px, so whole widget pixels land on exact frame positions.
struct Picture {
  Picture() {
    view.resize(960, 600);
    view.show();
    panel.attachTo(&view);
  }
  // Widget position of full-resolution pixel position (x, y).
  static QPoint at(double x, double y) {
    return QPoint(static_cast<int>(std::lround(80 + 1.25 * x)),
                  static_cast<int>(std::lround(1.25 * y)));
  }
  gslive::ThumbnailView view;
  TrackingPanel panel;
};

TEST(TemplateSelector, DragGivesTheExactFullResolutionBoxOfTheFrameShownAtPress) {
  gstracking::register_tracking_metatypes();
  Picture p;
  p.view.showThumbnail(thumbnail("cam_track", 100));
  ASSERT_EQ(p.view.mapping().imageRect(), QRectF(80, 0, 800, 600));
  QSignalSpy selected(&p.panel, &TrackingPanel::selectRequested);

  QTest::mousePress(&p.view, Qt::LeftButton, {}, Picture::at(300, 200));
  ASSERT_TRUE(p.panel.selector()->dragging());
  // Newer frames arrive during the drag; the operator chose from frame 100.
  p.view.showThumbnail(thumbnail("cam_track", 103));
  QTest::mouseMove(&p.view, Picture::at(320, 212));
  ASSERT_TRUE(p.panel.selector()->dragBoxPx().has_value());
  const QRectF band = *p.panel.selector()->dragBoxPx();  // frame pixels, unrounded
  EXPECT_NEAR(band.x(), 300, 1e-9);
  EXPECT_NEAR(band.y(), 200, 1e-9);
  EXPECT_NEAR(band.width(), 20, 1e-9);
  EXPECT_NEAR(band.height(), 12, 1e-9);
  p.view.showThumbnail(thumbnail("cam_track", 106));
  QTest::mouseMove(&p.view, Picture::at(340, 232));
  QTest::mouseRelease(&p.view, Qt::LeftButton, {}, Picture::at(340, 232));

  ASSERT_EQ(selected.count(), 1);
  const auto s = selected[0][0].value<protocol::SelectTemplate>();
  EXPECT_EQ(s.camera, "cam_track");
  EXPECT_EQ(s.frame_sequence, 100u);
  EXPECT_EQ(s.stamp_ns, 100 * kFramePeriodNs);
  EXPECT_EQ(s.x_px, 300.f);
  EXPECT_EQ(s.y_px, 200.f);
  EXPECT_EQ(s.width_px, 40.f);
  EXPECT_EQ(s.height_px, 32.f);
  EXPECT_FALSE(p.panel.selector()->dragging());
  EXPECT_EQ(p.panel.selectionText(), "requested: 300,200 40x32 px on cam_track frame 100");

  // Dragged up-left and past the picture's corner: normalised, clamped to the frame, corners
  // rounded to whole pixels (widget 79 -> -0.8 -> 0; widget 506 -> 340.8 -> 341).
  QTest::mousePress(&p.view, Qt::LeftButton, {}, QPoint(506, 300));
  QTest::mouseMove(&p.view, QPoint(2, 1));
  QTest::mouseRelease(&p.view, Qt::LeftButton, {}, QPoint(2, 1));
  ASSERT_EQ(selected.count(), 2);
  const auto c = selected[1][0].value<protocol::SelectTemplate>();
  EXPECT_EQ(c.frame_sequence, 106u);
  EXPECT_EQ(c.x_px, 0.f);
  EXPECT_EQ(c.y_px, 1.f);  // widget 1 -> 0.8 -> 1
  EXPECT_EQ(c.width_px, 341.f);
  EXPECT_EQ(c.height_px, 239.f);
}

TEST(TemplateSelector, TooSmallOtherCameraAndEscSendNothingAndSayWhy) {
  Picture p;
  p.view.showThumbnail(thumbnail("cam_track", 5));
  QSignalSpy selected(&p.panel, &TrackingPanel::selectRequested);
  QSignalSpy refused(p.panel.selector(), &gstracking::TemplateSelector::refused);

  // 7x20 full-resolution px: under the tracker's 8x8.
  QTest::mousePress(&p.view, Qt::LeftButton, {}, Picture::at(100, 100));
  QTest::mouseMove(&p.view, Picture::at(107, 120));
  QTest::mouseRelease(&p.view, Qt::LeftButton, {}, Picture::at(107, 120));
  EXPECT_EQ(selected.count(), 0);
  ASSERT_EQ(refused.count(), 1);
  EXPECT_EQ(refused[0][0].toString(), "box 7x20 px is too small, need at least 8x8");
  EXPECT_EQ(p.panel.selectionText(), "not sent: box 7x20 px is too small, need at least 8x8");

  // Esc during a drag cancels it.
  QTest::mousePress(&p.view, Qt::LeftButton, {}, Picture::at(100, 100));
  QTest::mouseMove(&p.view, Picture::at(200, 200));
  QTest::keyClick(&p.view, Qt::Key_Escape);
  EXPECT_FALSE(p.panel.selector()->dragging());
  QTest::mouseRelease(&p.view, Qt::LeftButton, {}, Picture::at(200, 200));
  EXPECT_EQ(selected.count(), 0);
  ASSERT_EQ(refused.count(), 2);
  EXPECT_EQ(refused[1][0].toString(), "selection cancelled (Esc)");

  // Another camera: no drag at all.
  p.view.showThumbnail(thumbnail("cam_omni", 6));
  QTest::mousePress(&p.view, Qt::LeftButton, {}, Picture::at(100, 100));
  EXPECT_FALSE(p.panel.selector()->dragging());
  QTest::mouseMove(&p.view, Picture::at(200, 200));
  QTest::mouseRelease(&p.view, Qt::LeftButton, {}, Picture::at(200, 200));
  EXPECT_EQ(selected.count(), 0);
  ASSERT_EQ(refused.count(), 3);
  EXPECT_EQ(refused[2][0].toString(), "select on cam_track (the picture is cam_omni)");
  EXPECT_EQ(p.panel.selectionText(), "not sent: select on cam_track (the picture is cam_omni)");

  // Right-click asks for a release; so does the button once the agent holds a template.
  QSignalSpy release(&p.panel, &TrackingPanel::releaseRequested);
  QTest::mouseClick(&p.view, Qt::RightButton, {}, Picture::at(100, 100));
  EXPECT_EQ(release.count(), 1);
  EXPECT_FALSE(p.panel.releaseButton()->isEnabled());  // no state yet: nothing to release
  p.panel.addTrackingState(state_for(6, 1));
  ASSERT_TRUE(p.panel.releaseButton()->isEnabled());
  p.panel.releaseButton()->click();
  EXPECT_EQ(release.count(), 2);
}

// Colour of the view's pixel at `at`, painted now.
QColor pixel(gslive::ThumbnailView& view, QPoint at) {
  return view.grab().toImage().pixelColor(at);
}

TEST(TrackingOverlay, DrawsTheBoxOfTheShownFrameColouredByState) {
  Picture p;
  // States for frames 99..101 with different boxes; the view shows frame 100.
  for (std::uint64_t n = 99; n <= 101; ++n) {
    protocol::TrackingState s = state_for(n, 1);
    s.box_x_px = n == 100 ? 300 : 100;  // 99 and 101 far to the left
    s.box_y_px = 200;
    s.box_width_px = 40;
    s.box_height_px = 32;
    s.u_px = s.box_x_px + 19.5f;  // the tracker's centre: x + (w - 1) / 2
    s.v_px = 215.5f;
    p.panel.addTrackingState(s);
  }
  p.view.showThumbnail(thumbnail("cam_track", 100));
  // The box's left edge at widget x = 80 + 1.25 * 300 = 455, from y = 250 to 290; right edge 505.
  const QColor left = pixel(p.view, QPoint(455, 275));
  EXPECT_GT(left.green(), 150) << left.name().toStdString();
  EXPECT_LT(left.red(), 100);
  EXPECT_GT(pixel(p.view, QPoint(505, 262)).green(), 150);
  EXPECT_GT(pixel(p.view, QPoint(470, 250)).green(), 150);  // top edge
  // The centre cross at (320, 216) full-res = widget (480, 270); inside elsewhere: the picture.
  EXPECT_GT(pixel(p.view, QPoint(480, 270)).green(), 150);
  EXPECT_LT(pixel(p.view, QPoint(462, 282)).green(), 30);
  // Frame 99's box (x = 100 -> widget 205) is not drawn for frame 100.
  EXPECT_LT(pixel(p.view, QPoint(205, 275)).green(), 30);

  // Lost: red, with the reason under the box.
  protocol::TrackingState lost = state_for(102, 3);
  lost.box_x_px = 300;
  lost.box_y_px = 200;
  lost.box_width_px = 40;
  lost.box_height_px = 32;
  lost.reason = "lost: 2 features passed the forward-backward check, need 5 for 6 frames";
  p.panel.addTrackingState(lost);
  p.view.showThumbnail(thumbnail("cam_track", 102));
  const QImage img = p.view.grab().toImage();
  const QColor red = img.pixelColor(455, 275);
  EXPECT_GT(red.red(), 150) << red.name().toStdString();
  EXPECT_LT(red.green(), 100);
  int red_text = 0;  // the reason is written just below the box (y 290 .. 310)
  for (int y = 291; y < 312; ++y)
    for (int x = 455; x < 700; ++x) red_text += img.pixelColor(x, y).red() > 150 ? 1 : 0;
  EXPECT_GT(red_text, 50);

  // During a drag the rubber band is drawn in the overlay's colour; other cameras get nothing.
  QTest::mousePress(&p.view, Qt::LeftButton, {}, Picture::at(400, 80));
  QTest::mouseMove(&p.view, Picture::at(480, 160));
  const QColor band = pixel(p.view, Picture::at(400, 120));
  EXPECT_GT(band.blue(), 150) << band.name().toStdString();
  EXPECT_LT(band.red(), 100);
  QTest::keyClick(&p.view, Qt::Key_Escape);
  QTest::mouseRelease(&p.view, Qt::LeftButton, {}, Picture::at(480, 160));
  EXPECT_LT(pixel(p.view, Picture::at(400, 120)).blue(), 30);
  gslink::ThumbnailFrame omni = thumbnail("cam_omni", 102);
  p.view.showThumbnail(omni);
  EXPECT_LT(pixel(p.view, QPoint(455, 275)).red(), 30);
}

TEST(TrackingStateRing, MatchesTheShownFrameOrTheNearestStampAndKeepsTwoSeconds) {
  gstracking::TrackingStateRing ring;
  for (std::uint64_t n = 0; n < 90; ++n) ring.push(state_for(n, 1));  // 3 s at 30 Hz
  ASSERT_NE(ring.newest(), nullptr);
  EXPECT_EQ(ring.size(), 61u);  // 2 s back from frame 89: frames 29 .. 89
  EXPECT_EQ(ring.best_match(50, 50 * kFramePeriodNs)->frame_sequence, 50u);
  // A thumbnail whose state has not come yet: the newest within 100 ms.
  EXPECT_EQ(ring.best_match(91, 91 * kFramePeriodNs)->frame_sequence, 89u);
  EXPECT_EQ(ring.best_match(95, 95 * kFramePeriodNs), nullptr);
  EXPECT_EQ(ring.best_match(10, 10 * kFramePeriodNs), nullptr);  // dropped from the ring
  ring.push(state_for(3, 1));  // stamps back by 2.9 s: a new source
  EXPECT_EQ(ring.size(), 1u);
}

TEST(TrackingPanel, ChartsTheErrorsControllerOutputsAndServoCommands) {
  TrackingPanel panel;
  for (std::uint64_t n = 0; n < 30; ++n) {
    protocol::TrackingState s = state_for(1000 + n, n < 20 ? 1 : 3);
    s.features = 40;
    s.match_score = 0.93f;
    s.err_u_px = 2.0f * static_cast<float>(n);
    s.err_v_px = -1.0f * static_cast<float>(n);
    s.pan_move_cnt = 0.5f * static_cast<float>(n);
    s.tilt_move_cnt = -0.25f * static_cast<float>(n);
    s.heading_change_rad = 0.01f * static_cast<float>(n);
    s.pan_cmd = 127.5f + static_cast<float>(n);
    s.tilt_cmd = 159.375f;
    if (n >= 20) s.reason = "lost: 2 features passed the forward-backward check, need 5";
    panel.addTrackingState(s);
  }
  panel.flush();
  EXPECT_EQ(panel.statesReceived(), 30u);
  EXPECT_EQ(panel.statusText(),
            "lost | 40 features | match 0.93 | lost: 2 features passed the forward-backward "
            "check, need 5");
  const auto* err_u = panel.chart(TrackingChart::pixel_error_px).series("u_px");
  const auto* err_v = panel.chart(TrackingChart::pixel_error_px).series("v_px");
  ASSERT_TRUE(err_u && err_v);
  // The error is a measurement only while tracking: 20 points, not 30.
  ASSERT_EQ(err_u->points().size(), 20);
  for (int n = 0; n < 20; ++n) {
    EXPECT_NEAR(err_u->points()[n].x(), n * kFramePeriodNs / 1e9, 1e-9);
    EXPECT_DOUBLE_EQ(err_u->points()[n].y(), 2.0 * n);
    EXPECT_DOUBLE_EQ(err_v->points()[n].y(), -1.0 * n);
  }
  const auto* pan = panel.chart(TrackingChart::platform_cnt).series("pan_move");
  const auto* tilt = panel.chart(TrackingChart::platform_cnt).series("tilt_move");
  const auto* heading = panel.chart(TrackingChart::heading_rad).series("heading_change");
  const auto* pan_cmd = panel.chart(TrackingChart::servo_cmd).series("pan");
  const auto* tilt_cmd = panel.chart(TrackingChart::servo_cmd).series("tilt");
  ASSERT_TRUE(pan && tilt && heading && pan_cmd && tilt_cmd);
  ASSERT_EQ(pan->points().size(), 30);
  EXPECT_DOUBLE_EQ(pan->points()[29].y(), 14.5);
  EXPECT_DOUBLE_EQ(tilt->points()[29].y(), -7.25);
  EXPECT_NEAR(heading->points()[29].y(), 0.29, 1e-6);
  EXPECT_DOUBLE_EQ(pan_cmd->points()[29].y(), 156.5);
  EXPECT_DOUBLE_EQ(tilt_cmd->points()[29].y(), 159.375);
  // Qt Charts got the same points in one replace() each.
  EXPECT_EQ(panel.chart(TrackingChart::pixel_error_px).lineSeries("u_px")->count(), 20);
  EXPECT_EQ(panel.chart(TrackingChart::servo_cmd).lineSeries("pan")->count(), 30);
  // Two lines of one chart are told apart by colour.
  EXPECT_NE(gscharts::series_style("u_px").colour, gscharts::series_style("v_px").colour);
  EXPECT_NE(gscharts::series_style("pan_move").colour, gscharts::series_style("tilt_move").colour);
  EXPECT_NE(gscharts::series_style("pan").colour, gscharts::series_style("tilt").colour);

  // Idle: no controller, so only the servo commands go on.
  panel.addTrackingState(state_for(1030, 0));
  panel.flush();
  EXPECT_EQ(pan->points().size(), 30);
  EXPECT_EQ(pan_cmd->points().size(), 31);
  EXPECT_FALSE(panel.releaseButton()->isEnabled());

  panel.clear();
  EXPECT_EQ(panel.statesReceived(), 0u);
  EXPECT_TRUE(err_u->empty());
  EXPECT_EQ(panel.states().size(), 0u);
}

TEST(TrackingPanel, HeadingSwitchRequestsAndFollowsTheStream) {
  TrackingPanel panel;
  QSignalSpy requested(&panel, &TrackingPanel::headingControlRequested);
  protocol::TrackingState s = state_for(1, 1);
  panel.addTrackingState(s);
  EXPECT_FALSE(panel.headingSwitch()->isChecked());

  panel.headingSwitch()->click();
  ASSERT_EQ(requested.count(), 1);
  EXPECT_TRUE(requested[0][0].toBool());
  // States from before the agent applied it do not flip the switch back...
  s = state_for(2, 1);
  panel.addTrackingState(s);
  EXPECT_TRUE(panel.headingSwitch()->isChecked());
  // ... the agent's "on" confirms it, and from then on the stream decides.
  s = state_for(3, 1);
  s.heading_enabled = 1;
  panel.addTrackingState(s);
  EXPECT_TRUE(panel.headingSwitch()->isChecked());
  s = state_for(4, 1);
  s.heading_enabled = 0;  // switched off elsewhere (another ground station, a restart)
  panel.addTrackingState(s);
  EXPECT_FALSE(panel.headingSwitch()->isChecked());
  EXPECT_EQ(requested.count(), 1);  // following the stream requests nothing
}

TEST(TrackingCommands, BuildTheBodiesTheAgentDecodes) {
  protocol::SelectTemplate sel;
  sel.frame_sequence = 812;
  sel.stamp_ns = 27'066'666'666;
  sel.x_px = 301;
  sel.y_px = 220;
  sel.width_px = 36;
  sel.height_px = 36;
  const auto c = gstracking::select_command(sel);
  EXPECT_EQ(c.kind, protocol::CommandKind::select_template);
  EXPECT_EQ(c.description, "select_template cam_track frame 812: 301,220 36x36 px");
  const auto back = protocol::decode_struct<protocol::SelectTemplate>(c.body);
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, sel);

  const auto r = gstracking::release_command();
  EXPECT_EQ(r.kind, protocol::CommandKind::release_template);
  EXPECT_TRUE(r.body.empty());
  EXPECT_EQ(r.description, "release_template");

  const auto h = gstracking::heading_command(true);
  EXPECT_EQ(h.kind, protocol::CommandKind::set_heading_control);
  EXPECT_EQ(h.description, "set_heading_control on");
  const auto hb = protocol::decode_struct<protocol::SetHeadingControl>(h.body);
  ASSERT_TRUE(hb);
  EXPECT_EQ(hb->enabled, 1);
  EXPECT_EQ(
      protocol::decode_struct<protocol::SetHeadingControl>(gstracking::heading_command(false).body)
          ->enabled,
      0);
}

TEST(TrackingPanel, ConnectCommandsHandsTheRequestsToTheLinkWorker) {
  // No link: the worker reports each command as not sent, with the panel's description.
  gslink::LinkWorker worker;
  TrackingPanel panel;
  panel.connectCommands(&worker);
  QSignalSpy reports(&worker, &gslink::LinkWorker::commandReport);
  panel.headingSwitch()->click();
  protocol::SelectTemplate sel;
  sel.frame_sequence = 7;
  sel.width_px = sel.height_px = 10;
  emit panel.selectRequested(sel);
  emit panel.releaseRequested();
  ASSERT_TRUE(wait_until([&] { return reports.count() >= 3; }, 2000));
  std::vector<QString> descriptions;
  for (const auto& r : reports)
    descriptions.push_back(r[0].value<gslink::CommandReport>().description);
  EXPECT_EQ(descriptions[0], "set_heading_control on");
  EXPECT_EQ(descriptions[1], "select_template cam_track frame 7: 0,0 10x10 px");
  EXPECT_EQ(descriptions[2], "release_template");
}

// ---- Against the real agent ------------------------------------------------------------------

struct RealAgentLoop {
  RealAgentLoop()
      : agent(files.keyFile(), {"--source", "sim", "--scenario", "hover-static-target"}) {
    view.resize(640, 480);  // a 320x240 thumbnail drawn at 640x480: 1 widget px = 1 frame px
    view.show();
    view.setCamera(QString::fromLatin1(gstracking::kTrackingCamera));
    panel.attachTo(&view);
    panel.connectCommands(&worker);
    QObject::connect(&worker, &gslink::LinkWorker::thumbnailReceived, &view,
                     &gslive::ThumbnailView::showThumbnail);
    QObject::connect(&worker, &gslink::LinkWorker::trackingStateReceived, &panel,
                     &TrackingPanel::addTrackingState);
    QObject::connect(&worker, &gslink::LinkWorker::trackingStateReceived,
                     [this](const protocol::TrackingState& s) { states.push_back(s); });
    QObject::connect(&worker, &gslink::LinkWorker::commandReport,
                     [this](const gslink::CommandReport& r) { reports.push_back(r); });
  }
  // Waits for the outcome of the last command whose description starts with `prefix`.
  std::optional<gslink::CommandReport> outcome(const QString& prefix, int timeout_ms) {
    std::optional<gslink::CommandReport> found;
    wait_until(
        [&] {
          for (const auto& r : reports) {
            if (r.description.startsWith(prefix) && r.status != gslink::CommandReport::Status::sent)
              found = r;
          }
          return found.has_value();
        },
        timeout_ms);
    return found;
  }
  std::string log() {
    std::string text = agent.output().toStdString();
    for (const auto& r : reports)
      text += "\nreport: " + r.description.toStdString() + " " + r.reason.toStdString();
    return text;
  }

  TestFiles files;
  AgentProcess agent;
  gslink::LinkWorker worker;
  gslive::ThumbnailView view;
  TrackingPanel panel;
  std::vector<protocol::TrackingState> states;
  std::vector<gslink::CommandReport> reports;
};

TEST(RealAgentTracking, SelectOnTheMarkTracksThenReleaseAndHeadingSwitchFollow) {
  RealAgentLoop t;
  ASSERT_NE(t.agent.port(), 0) << t.agent.output().toStdString();
  // The simulator takes a few seconds to open; until then the agent's health lists no cameras
  // and set_thumbnails would be rejected.
  bool have_track_camera = false;
  const auto health = QObject::connect(
      &t.worker, &gslink::LinkWorker::healthReceived, [&](const protocol::AgentHealth& h) {
        for (const auto& c : h.cameras)
          have_track_camera = have_track_camera || c.name == "cam_track";
      });
  t.worker.connectTo(QStringLiteral("127.0.0.1:%1").arg(t.agent.port()), t.files.keyFile());
  const bool opened = wait_until([&] { return have_track_camera; }, 15000);
  QObject::disconnect(health);
  ASSERT_TRUE(opened) << t.log();

  // The agent streams cam_omni by default; ask for the tracking camera.
  protocol::SetThumbnails thumbs;
  thumbs.camera = gstracking::kTrackingCamera;
  thumbs.max_width = 320;
  thumbs.rate_hz = 15;
  t.worker.sendCommand(protocol::CommandKind::set_thumbnails, protocol::encode_struct(thumbs),
                       QStringLiteral("set_thumbnails cam_track"));
  ASSERT_TRUE(wait_until([&] { return t.view.hasFrame(); }, 10000)) << t.log();
  ASSERT_EQ(t.view.frame().info.camera, "cam_track");
  ASSERT_EQ(t.view.frame().image.size(), QSize(320, 240));
  ASSERT_EQ(t.view.mapping().imageRect(), QRectF(0, 0, 640, 480));
  ASSERT_TRUE(wait_until([&] { return !t.states.empty(); }, 3000))
      << "TrackingState streams at 30 Hz from the start";
  EXPECT_EQ(t.states.back().state, 0) << "idle before a selection";

  // The vehicle hovers with the ground mark at the image centre (301,220 36x36 px around it),
  // whenever the thumbnail comes: a slow machine cannot make the test miss it.
  const gslink::ThumbnailFrame seen = t.view.frame();
  std::printf("[          ] drag on cam_track frame %llu at %.3f s of source time\n",
              static_cast<unsigned long long>(seen.info.frame_sequence),
              static_cast<double>(seen.info.stamp_ns) / 1e9);
  QSignalSpy selected(&t.panel, &TrackingPanel::selectRequested);
  QTest::mousePress(&t.view, Qt::LeftButton, {}, QPoint(301, 220));
  QTest::mouseMove(&t.view, QPoint(320, 240));
  QTest::mouseRelease(&t.view, Qt::LeftButton, {}, QPoint(337, 256));
  ASSERT_EQ(selected.count(), 1);
  const auto sel = selected[0][0].value<protocol::SelectTemplate>();
  EXPECT_EQ(sel.frame_sequence, seen.info.frame_sequence);
  EXPECT_EQ(sel.stamp_ns, seen.info.stamp_ns);
  EXPECT_EQ(QRectF(sel.x_px, sel.y_px, sel.width_px, sel.height_px), QRectF(301, 220, 36, 36));

  const auto applied = t.outcome("select_template", 5000);
  ASSERT_TRUE(applied) << t.log();
  ASSERT_EQ(applied->status, gslink::CommandReport::Status::applied)
      << applied->reason.toStdString();
  // The agent tracked from the frame seen to its newest at once: tracking, on the mark.
  const std::size_t before = t.states.size();
  std::optional<protocol::TrackingState> first;
  ASSERT_TRUE(wait_until(
      [&] {
        for (std::size_t i = before; i < t.states.size() && !first; ++i)
          if (t.states[i].state == 1) first = t.states[i];
        return first.has_value();
      },
      3000))
      << t.log();
  // Box centre 301 + 35/2 = 318.5, 237.5 (pixel-centre coordinates).
  EXPECT_NEAR(first->u_px, 318.5, 30) << first->u_px << "," << first->v_px;
  EXPECT_NEAR(first->v_px, 237.5, 30);
  EXPECT_NEAR(first->box_width_px, 36, 4);
  EXPECT_GE(first->features, 5);
  // The overlay draws the tracked box in green on the thumbnail it belongs to.
  ASSERT_TRUE(wait_until(
      [&] {
        const auto* m = t.panel.states().best_match(t.view.frame().info.frame_sequence,
                                                    t.view.frame().info.stamp_ns);
        return m && m->state == 1;
      },
      2000));
  const auto* m =
      t.panel.states().best_match(t.view.frame().info.frame_sequence, t.view.frame().info.stamp_ns);
  const QImage shot = t.view.grab().toImage();
  const QRectF box = t.view.mapping().toWidget(
      QRectF(m->box_x_px, m->box_y_px, m->box_width_px, m->box_height_px));
  // A row counts when one of the three columns around the edge is green: an antialiased line at
  // a sub-pixel position is blended over two columns.
  int green = 0;
  const int edge_x = static_cast<int>(std::lround(box.left()));
  for (int y = static_cast<int>(box.top()) - 1; y <= static_cast<int>(box.bottom()) + 1; ++y) {
    bool any = false;
    for (int x = edge_x - 1; x <= edge_x + 1; ++x) {
      const QColor c = shot.pixelColor(x, y);
      any = any || (c.green() > 150 && c.red() < 120);
    }
    green += any ? 1 : 0;
  }
  EXPECT_GT(green, box.height() / 2) << "green pixels on the box's left edge";
  // A second of the closed loop (30 states, however slowly a loaded machine sends them; the GS
  // in this process can starve a sanitizer-built agent): still tracking near the centre, and the
  // panel shows it. The loop's accuracy against the target's true projection is checked on the
  // whole agent in tests/agent/tracking_accuracy_test.cpp.
  ASSERT_TRUE(wait_until([&] { return t.states.size() >= before + 30; }, 20000)) << t.log();
  const protocol::TrackingState later = t.states.back();
  EXPECT_EQ(later.state, 1) << later.reason;
  EXPECT_LT(std::hypot(later.err_u_px, later.err_v_px), 60.f);
  t.panel.flush();
  EXPECT_TRUE(t.panel.statusText().startsWith("tracking | ")) << t.panel.statusText().toStdString();
  EXPECT_TRUE(t.panel.statusText().contains(" features | ")) << t.panel.statusText().toStdString();
  EXPECT_GE(t.panel.chart(TrackingChart::pixel_error_px).series("u_px")->points().size(), 20);

  // Release (the button is enabled while a template is held) -> idle.
  ASSERT_TRUE(t.panel.releaseButton()->isEnabled());
  t.panel.releaseButton()->click();
  const auto released = t.outcome("release_template", 5000);
  ASSERT_TRUE(released) << t.log();
  EXPECT_EQ(released->status, gslink::CommandReport::Status::applied)
      << released->reason.toStdString();
  ASSERT_TRUE(wait_until([&] { return t.states.back().state == 0; }, 3000)) << t.log();
  EXPECT_TRUE(t.panel.statusText().startsWith("idle | ")) << t.panel.statusText().toStdString();

  // The heading switch: the agent's heading_enabled follows, and the switch shows it.
  ASSERT_EQ(t.states.back().heading_enabled, 0);
  t.panel.headingSwitch()->click();
  const auto on = t.outcome("set_heading_control on", 5000);
  ASSERT_TRUE(on) << t.log();
  EXPECT_EQ(on->status, gslink::CommandReport::Status::applied);
  ASSERT_TRUE(wait_until([&] { return t.states.back().heading_enabled == 1; }, 3000)) << t.log();
  EXPECT_TRUE(t.panel.headingSwitch()->isChecked());
  t.panel.headingSwitch()->click();
  ASSERT_TRUE(t.outcome("set_heading_control off", 5000)) << t.log();
  ASSERT_TRUE(wait_until([&] { return t.states.back().heading_enabled == 0; }, 3000)) << t.log();
  EXPECT_FALSE(t.panel.headingSwitch()->isChecked());
}

}  // namespace
}  // namespace vireo::gstest
