// The attitude panel: vision against onboard and truth in three charts, the error table for a
// stream with a known error (exact bias and RMSE), the vision yaw offset, invalid frames counted
// but not plotted, the skyline overlay drawn where the ellipse is and matched to the frame by
// stamp, clear(); and against the real agent flying the simulator.
#include <gtest/gtest.h>

#include <QChart>
#include <QChartView>
#include <QImage>
#include <QLabel>
#include <QLineSeries>
#include <QPainter>
#include <QTableWidget>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "agent_process.h"
#include "attitude/attitude_panel.h"
#include "attitude/estimate_ring.h"
#include "attitude/skyline_overlay.h"
#include "link/link_worker.h"
#include "live/frame_mapping.h"
#include "live/thumbnail_view.h"
#include "test_files.h"
#include "wait.h"

namespace vireo::gstest {
namespace {

using gsattitude::AttitudePanel;
using gsattitude::Axis;
using gsattitude::EstimateRing;
using gsattitude::SkylineOverlay;

constexpr double kRadPerDeg = std::numbers::pi / 180;
constexpr std::int64_t kMsNs = 1'000'000;
constexpr std::int64_t kOriginNs = 100'000 * kMsNs;  // source time of the first message: 100 s
const QColor kBackground(60, 60, 60);

double wrap_deg(double deg) {
  return std::remainder(deg, 360.0);
}

// The crafted flight: linear in time, so interpolating the 20 Hz reference at the 15 Hz vision
// frames is exact and every error is the one put in.
double onboard_roll_deg(double t) {
  return -5 + 1.0 * t;
}
double onboard_pitch_deg(double t) {
  return 3 - 0.5 * t;
}
double onboard_yaw_deg(double t) {
  return 170 + 4 * t;
}  // crosses +180 at t = 2.5 s
constexpr double kTruthRollDeg = -0.3, kTruthPitchDeg = 0.2, kTruthYawDeg = 1.0;  // truth - onboard

protocol::VehicleState state_at(double t, bool truth = true) {
  protocol::VehicleState s;
  s.stamp_ns = kOriginNs + std::llround(t * 1e9);
  s.onboard.valid = 1;
  s.onboard.roll_rad = static_cast<float>(onboard_roll_deg(t) * kRadPerDeg);
  s.onboard.pitch_rad = static_cast<float>(onboard_pitch_deg(t) * kRadPerDeg);
  s.onboard.yaw_rad = static_cast<float>(wrap_deg(onboard_yaw_deg(t)) * kRadPerDeg);
  if (truth) {
    s.truth = s.onboard;
    s.truth.roll_rad = static_cast<float>((onboard_roll_deg(t) + kTruthRollDeg) * kRadPerDeg);
    s.truth.pitch_rad = static_cast<float>((onboard_pitch_deg(t) + kTruthPitchDeg) * kRadPerDeg);
    s.truth.yaw_rad = static_cast<float>(wrap_deg(onboard_yaw_deg(t) + kTruthYawDeg) * kRadPerDeg);
  }
  return s;
}

protocol::AttitudeEstimate estimate_at(double t, double roll_deg, double pitch_deg,
                                       double yaw_deg) {
  protocol::AttitudeEstimate e;
  e.stamp_ns = kOriginNs + std::llround(t * 1e9);
  e.valid = e.yaw_valid = 1;
  e.roll_rad = static_cast<float>(roll_deg * kRadPerDeg);
  e.pitch_rad = static_cast<float>(pitch_deg * kRadPerDeg);
  e.yaw_rad = static_cast<float>(yaw_deg * kRadPerDeg);
  return e;
}

/// Mean and root mean square of `errors`.
std::pair<double, double> bias_rmse(const std::vector<double>& errors) {
  double sum = 0, sum_sq = 0;
  for (double e : errors) {
    sum += e;
    sum_sq += e * e;
  }
  const double n = static_cast<double>(errors.size());
  return {sum / n, std::sqrt(sum_sq / n)};
}

// 10 s: states at 20 Hz, vision at 15 Hz = onboard + a bias and Gaussian noise (roll, pitch),
// the compass drifting 0.02 deg/s (yaw). Frame k % 10 == 3 refused by the skyline, k % 10 == 7
// by the compass only. The expected figures are computed from what was sent.
struct KnownErrorFlight {
  static constexpr int kStates = 201, kFrames = 150;
  static constexpr double kRollBiasDeg = 0.5, kPitchBiasDeg = -0.25, kYawDriftDegPerS = 0.02;

  explicit KnownErrorFlight(AttitudePanel& panel) {
    std::mt19937 rng(7);
    std::normal_distribution<double> noise_deg(0, 0.2);
    int next_state = 0;
    for (int k = 0; k < kFrames; ++k) {
      const double t = k / 15.0;
      while (next_state < kStates && next_state * 0.05 <= t) {
        panel.addVehicleState(state_at(next_state++ * 0.05));
      }
      const double roll_err = kRollBiasDeg + noise_deg(rng);
      const double pitch_err = kPitchBiasDeg + noise_deg(rng);
      const double yaw_err = kYawDriftDegPerS * t;
      // The compass starts at 0 on the first frame, then follows the heading.
      auto e = estimate_at(t, onboard_roll_deg(t) + roll_err, onboard_pitch_deg(t) + pitch_err,
                           onboard_yaw_deg(t) - onboard_yaw_deg(0) + yaw_err);
      if (k % 10 == 3) {
        e.valid = e.yaw_valid = 0;
        e.roll_rad = e.pitch_rad = e.yaw_rad = 0;
        e.reason = "skyline: 12 points, need 40";
        refused_t.push_back(t);
      } else if (k % 10 == 7) {
        e.yaw_valid = 0;
        e.yaw_rad = 0;
        e.reason = "compass: match score 0.31 < 0.50";
      }
      if (e.valid) {
        frame_t.push_back(t);
        roll.push_back(roll_err);
        pitch.push_back(pitch_err);
      }
      if (e.yaw_valid) {
        yaw_t.push_back(t);
        yaw.push_back(yaw_err);
      }
      panel.addEstimate(e);
    }
    while (next_state < kStates) panel.addVehicleState(state_at(next_state++ * 0.05));
  }

  /// Errors of frames with t >= t_min, moved by `offset`.
  static std::vector<double> from(const std::vector<double>& t, const std::vector<double>& err,
                                  double t_min, double offset) {
    std::vector<double> out;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] >= t_min) out.push_back(err[i] + offset);
    }
    return out;
  }

  std::vector<double> frame_t, roll, pitch, yaw_t, yaw, refused_t;
};

void expect_stats(const std::optional<gscharts::ErrorStats>& s, std::vector<double> errors,
                  double tolerance, const char* what) {
  SCOPED_TRACE(what);
  ASSERT_TRUE(s.has_value());
  const auto [bias, rmse] = bias_rmse(errors);
  EXPECT_EQ(s->samples, errors.size());
  EXPECT_NEAR(s->bias, bias, tolerance);
  EXPECT_NEAR(s->rmse, rmse, tolerance);
}

TEST(AttitudePanel, TableGivesTheBiasAndRmseOfAKnownError) {
  AttitudePanel panel;
  const KnownErrorFlight f(panel);
  panel.flush();
  const auto& table = panel.table();
  // float radians on the wire: ~1e-6 deg for roll/pitch, ~5e-5 deg at a 210 deg heading.
  using F = KnownErrorFlight;
  expect_stats(table.axis(Axis::roll).vs_onboard, F::from(f.frame_t, f.roll, 0, 0), 1e-4,
               "roll vs onboard");
  expect_stats(table.axis(Axis::roll).vs_truth, F::from(f.frame_t, f.roll, 0, -kTruthRollDeg), 1e-4,
               "roll vs truth");
  expect_stats(table.axis(Axis::pitch).vs_onboard, F::from(f.frame_t, f.pitch, 0, 0), 1e-4,
               "pitch vs onboard");
  expect_stats(table.axis(Axis::pitch).vs_truth, F::from(f.frame_t, f.pitch, 0, -kTruthPitchDeg),
               1e-4, "pitch vs truth");
  expect_stats(table.axis(Axis::yaw).vs_onboard, F::from(f.yaw_t, f.yaw, 0, 0), 1e-3,
               "yaw vs onboard");
  // Against truth the vision yaw is anchored to truth at the first sample (as vireo-score
  // does): the onboard's constant 1 deg yaw error is not the compass's.
  ASSERT_TRUE(panel.truthAnchorDeg());
  EXPECT_NEAR(*panel.truthAnchorDeg(), kTruthYawDeg, 1e-4);
  expect_stats(table.axis(Axis::yaw).vs_truth, F::from(f.yaw_t, f.yaw, 0, 0), 1e-3, "yaw vs truth");
  // The noise is what it is; the bias is the one put in.
  EXPECT_NEAR(table.axis(Axis::roll).vs_onboard->bias, F::kRollBiasDeg, 0.05);
  EXPECT_NEAR(table.axis(Axis::pitch).vs_onboard->bias, F::kPitchBiasDeg, 0.05);

  // The widget shows the same numbers, 2 decimals.
  const QTableWidget* w = panel.tableWidget();
  EXPECT_EQ(w->item(0, 0)->text(),
            QString::number(table.axis(Axis::roll).vs_onboard->rmse, 'f', 2));
  EXPECT_EQ(w->item(1, 3)->text(), QString::number(table.axis(Axis::pitch).vs_truth->bias, 'f', 2));

  // Frames: 150, of which 15 refused by the skyline, 15 more by the compass only.
  EXPECT_EQ(table.frames, 150u);
  EXPECT_EQ(table.valid_frames, 135u);
  EXPECT_EQ(table.yaw_valid_frames, 120u);
  EXPECT_DOUBLE_EQ(table.validPercent(), 90.0);
  EXPECT_DOUBLE_EQ(table.yawValidPercent(), 80.0);
  EXPECT_EQ(table.last_reason, "compass: match score 0.31 < 0.50");  // frame 147
  EXPECT_NEAR(table.last_reason_t_s, 147 / 15.0, 1e-9);
  EXPECT_TRUE(table.last_frame_valid);  // frame 149
  const QString label = panel.validityLabel()->text();
  EXPECT_TRUE(label.startsWith("valid 90.0 % (yaw 80.0 %) of 150 frames")) << label.toStdString();
  EXPECT_TRUE(label.contains("compass: match score 0.31 < 0.50")) << label.toStdString();
}

TEST(AttitudePanel, RefusedFramesAreCountedButNotPlotted) {
  AttitudePanel panel;
  const KnownErrorFlight f(panel);
  panel.flush();
  const auto* roll = panel.chart(Axis::roll).series("vision");
  const auto* yaw = panel.chart(Axis::yaw).series("vision");
  ASSERT_TRUE(roll && yaw);
  EXPECT_EQ(roll->points().size(), 135);
  EXPECT_EQ(yaw->points().size(), 120);
  for (const QPointF& p : roll->points()) {
    for (double t : f.refused_t) ASSERT_NE(p.x(), t) << "a refused frame was plotted";
    EXPECT_NEAR(p.y(), onboard_roll_deg(p.x()) + 0.5, 1.0);  // not the zeros of a refusal
  }
  EXPECT_EQ(panel.chart(Axis::roll).series("onboard")->points().size(), 201);
  EXPECT_EQ(panel.chart(Axis::roll).series("truth")->points().size(), 201);
  EXPECT_EQ(panel.estimatesReceived(), 150u);
  EXPECT_EQ(panel.statesReceived(), 201u);
}

TEST(AttitudePanel, StatisticsCoverOnlyTheVisibleWindow) {
  AttitudePanel panel;
  const KnownErrorFlight f(panel);
  panel.setWindowSeconds(5);
  panel.flush();  // the newest stamp is the last state's, t = 10 s: the window is [5, 10]
  const auto& table = panel.table();
  using F = KnownErrorFlight;
  expect_stats(table.axis(Axis::roll).vs_onboard, F::from(f.frame_t, f.roll, 5, 0), 1e-4,
               "roll, last 5 s");
  expect_stats(table.axis(Axis::yaw).vs_onboard, F::from(f.yaw_t, f.yaw, 5, 0), 1e-3,
               "yaw, last 5 s");
  EXPECT_EQ(table.frames, 75u);  // frames 75..149
  EXPECT_EQ(table.valid_frames, 75u - 7u);
  EXPECT_EQ(panel.chart(Axis::roll).series("vision")->points().front().x(), 75 / 15.0);
}

TEST(AttitudePanel, VisionYawIsOffsetByTheOnboardYawAtItsFirstSample) {
  AttitudePanel panel;
  const KnownErrorFlight f(panel);
  panel.flush();
  // The compass's first frame is at t = 0, where onboard reads 170 deg.
  ASSERT_TRUE(panel.yawOffsetDeg());
  EXPECT_NEAR(*panel.yawOffsetDeg(), onboard_yaw_deg(0), 1e-4);
  const auto& vision = panel.chart(Axis::yaw).series("vision")->points();
  EXPECT_NEAR(vision.front().y(), onboard_yaw_deg(0), 1e-4);
  // Past +180 the line goes on (unwrapped), 0.02 deg/s of drift above onboard.
  EXPECT_NEAR(vision.back().y(), onboard_yaw_deg(vision.back().x()) + 0.02 * vision.back().x(),
              1e-3);
  EXPECT_GT(vision.back().y(), 200.0);
  for (qsizetype i = 1; i < vision.size(); ++i) {
    ASSERT_LT(std::abs(vision[i].y() - vision[i - 1].y()), 2.0) << "a jump at " << vision[i].x();
  }
  const QString title = panel.chart(Axis::yaw).view()->chart()->title();
  EXPECT_TRUE(title.contains("+170.0")) << title.toStdString();
  EXPECT_TRUE(title.contains("onboard")) << title.toStdString();
}

TEST(AttitudePanel, YawOffsetWaitsForAnOnboardYawAroundTheSample) {
  // Connected mid-flight: the compass already reads 37 deg, and the first estimates come before
  // the first state.
  AttitudePanel panel;
  const double compass_at_0 = 37;
  const auto vision_yaw = [&](double t) { return compass_at_0 + onboard_yaw_deg(t) - 170; };
  for (double t : {0.0, 1 / 15.0}) {
    panel.addEstimate(estimate_at(t, onboard_roll_deg(t), onboard_pitch_deg(t), vision_yaw(t)));
  }
  EXPECT_FALSE(panel.yawOffsetDeg());
  EXPECT_EQ(panel.chart(Axis::yaw).series("vision"), nullptr) << "nothing drawn without offset";
  // States from t = 0.02 s: the frame at 0 has no onboard yaw before it, the one at 1/15 has.
  panel.addVehicleState(state_at(0.02));
  EXPECT_FALSE(panel.yawOffsetDeg());
  panel.addVehicleState(state_at(0.07));
  ASSERT_TRUE(panel.yawOffsetDeg());
  EXPECT_NEAR(*panel.yawOffsetDeg(), onboard_yaw_deg(1 / 15.0) - vision_yaw(1 / 15.0), 1e-4);
  const auto& vision = panel.chart(Axis::yaw).series("vision")->points();
  ASSERT_EQ(vision.size(), 2);  // both, with the one offset
  EXPECT_NEAR(vision[0].y(), onboard_yaw_deg(0), 1e-4);
  EXPECT_NEAR(vision[1].y(), onboard_yaw_deg(1 / 15.0), 1e-4);
}

TEST(AttitudePanel, YawWithoutOnboardIsDrawnRelativeAfterAWait) {
  AttitudePanel panel;
  for (int k = 0; k <= 45; ++k) {  // 3 s of vision alone
    const double t = k / 15.0;
    panel.addEstimate(estimate_at(t, 1, 2, 4 * t));
    if (t <= AttitudePanel::kYawOffsetWaitS) {
      EXPECT_FALSE(panel.yawOffsetDeg()) << t;
    }
  }
  panel.flush();
  ASSERT_TRUE(panel.yawOffsetDeg());
  EXPECT_EQ(*panel.yawOffsetDeg(), 0.0);
  EXPECT_EQ(panel.chart(Axis::yaw).series("vision")->points().size(), 46);
  EXPECT_TRUE(panel.chart(Axis::yaw).view()->chart()->title().contains("relative"));
  EXPECT_FALSE(panel.table().axis(Axis::roll).vs_onboard) << "no onboard line to compare with";
}

TEST(EstimateRing, FindsTheEstimateClosestToAStampWithinTheLimit) {
  EstimateRing ring;
  const auto at = [](std::int64_t stamp_ns) {
    protocol::AttitudeEstimate e;
    e.stamp_ns = stamp_ns;
    return e;
  };
  for (int k = 0; k < 75; ++k) ring.add(at(kOriginNs + k * 200 * kMsNs / 3));  // 5 s at 15 Hz
  // Only the last 2 s are kept: 31 frames (k = 44..74).
  EXPECT_EQ(ring.size(), 31u);
  EXPECT_EQ(ring.oldest().stamp_ns, kOriginNs + 44 * 200 * kMsNs / 3);
  const std::int64_t s60 = kOriginNs + 60 * 200 * kMsNs / 3;
  const std::int64_t max = SkylineOverlay::kMaxStampDiffNs;
  ASSERT_NE(ring.closest(s60, max), nullptr);
  EXPECT_EQ(ring.closest(s60, max)->stamp_ns, s60);
  EXPECT_EQ(ring.closest(s60 + 30 * kMsNs, max)->stamp_ns, s60);  // 30 ms after 60, 37 before 61
  EXPECT_EQ(ring.closest(s60 + 40 * kMsNs, max)->stamp_ns, s60 + 200 * kMsNs / 3);
  const std::int64_t newest = ring.newest().stamp_ns;
  EXPECT_EQ(ring.closest(newest + 500 * kMsNs, max)->stamp_ns, newest);
  EXPECT_EQ(ring.closest(newest + 501 * kMsNs, max), nullptr);
  EXPECT_EQ(ring.closest(kOriginNs, max), nullptr) << "dropped: older than 2 s";
  // A late one lands in order; a restart (3 s back) starts the ring again.
  ring.add(at(s60 + 10 * kMsNs));
  EXPECT_EQ(ring.closest(s60 + 12 * kMsNs, max)->stamp_ns, s60 + 10 * kMsNs);
  ring.add(at(kOriginNs));
  EXPECT_EQ(ring.size(), 1u);
}

// A 320x240 thumbnail of a 640x480 omni frame, drawn 640x480: one widget pixel per frame pixel.
gslink::ThumbnailFrame omni_frame(std::int64_t stamp_ns, const char* camera = "cam_omni") {
  gslink::ThumbnailFrame f;
  f.info.camera = camera;
  f.info.stamp_ns = stamp_ns;
  f.info.full_width = 640;
  f.info.full_height = 480;
  f.info.width = 320;
  f.info.height = 240;
  f.image = QImage(320, 240, QImage::Format_RGB32);
  f.image.fill(kBackground);
  return f;
}

protocol::AttitudeEstimate with_ellipse(std::int64_t stamp_ns, double cx, double cy, double a,
                                        double b, double angle_deg) {
  protocol::AttitudeEstimate e;
  e.stamp_ns = stamp_ns;
  e.valid = e.yaw_valid = 1;
  e.ellipse_cx_px = static_cast<float>(cx);
  e.ellipse_cy_px = static_cast<float>(cy);
  e.ellipse_a_px = static_cast<float>(a);
  e.ellipse_b_px = static_cast<float>(b);
  e.ellipse_angle_rad = static_cast<float>(angle_deg * kRadPerDeg);
  return e;
}

/// Continuous frame pixel at parameter `theta_deg` on the ellipse, scaled by `scale`.
QPointF ellipse_point(const protocol::AttitudeEstimate& e, double theta_deg, double scale = 1) {
  const double th = theta_deg * kRadPerDeg, ca = std::cos(e.ellipse_angle_rad),
               sa = std::sin(e.ellipse_angle_rad);
  const double x = scale * e.ellipse_a_px * std::cos(th), y = scale * e.ellipse_b_px * std::sin(th);
  return {e.ellipse_cx_px + 0.5 + ca * x - sa * y, e.ellipse_cy_px + 0.5 + sa * x + ca * y};
}

/// Whether a pixel within 1 px of `p` has colour `c`.
bool has_colour_near(const QImage& image, QPointF p, const QColor& c) {
  const int x0 = static_cast<int>(std::floor(p.x())), y0 = static_cast<int>(std::floor(p.y()));
  for (int y = y0 - 1; y <= y0 + 1; ++y) {
    for (int x = x0 - 1; x <= x0 + 1; ++x) {
      if (!image.rect().contains(x, y)) continue;
      const QColor q = image.pixelColor(x, y);
      if (std::abs(q.red() - c.red()) + std::abs(q.green() - c.green()) +
              std::abs(q.blue() - c.blue()) <
          40)
        return true;
    }
  }
  return false;
}

/// The overlay drawn over a 640x480 background for `frame`.
QImage paint_overlay(gslive::FrameOverlay& overlay, const gslink::ThumbnailFrame& frame) {
  QImage image(640, 480, QImage::Format_RGB32);
  image.fill(kBackground);
  QPainter p(&image);
  p.setRenderHint(QPainter::Antialiasing);
  const gslive::FrameMapping map(QSizeF(640, 480), QSizeF(320, 240), QSizeF(640, 480));
  overlay.paint(p, map, frame);
  return image;
}

int count_colour(const QImage& image, const QColor& c) {
  int n = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const QColor q = image.pixelColor(x, y);
      n += std::abs(q.red() - c.red()) + std::abs(q.green() - c.green()) +
                       std::abs(q.blue() - c.blue()) <
                   40
               ? 1
               : 0;
    }
  }
  return n;
}

TEST(SkylineOverlay, DrawsTheRotatedEllipseAndThePointsWhereTheEstimateSays) {
  AttitudePanel panel;
  auto e = with_ellipse(kOriginNs, 319.5, 239.5, 150, 100, 30);
  e.skyline.push_back({100, 240});
  panel.addEstimate(e);
  const auto overlay = panel.makeSkylineOverlay();
  const QColor green = gsattitude::skyline_colour(true);

  // Through ThumbnailView, as on screen: 640x480 widget, no bars.
  gslive::ThumbnailView view;
  view.resize(640, 480);
  view.addOverlay(panel.makeSkylineOverlay());
  view.showThumbnail(omni_frame(kOriginNs));
  ASSERT_EQ(view.mapping().imageRect(), QRectF(0, 0, 640, 480));
  QImage shown(640, 480, QImage::Format_RGB32);
  view.render(&shown);

  for (const QImage& image : {paint_overlay(*overlay, omni_frame(kOriginNs)), shown}) {
    for (int th = 0; th < 360; th += 15) {
      EXPECT_TRUE(has_colour_near(image, ellipse_point(e, th), green)) << "on the ellipse " << th;
      EXPECT_FALSE(has_colour_near(image, ellipse_point(e, th, 0.9), green)) << "inside " << th;
      EXPECT_FALSE(has_colour_near(image, ellipse_point(e, th, 1.1), green)) << "outside " << th;
    }
    // Rotated by +30 deg (towards +v): the unrotated ellipse's ends are not on it.
    EXPECT_FALSE(has_colour_near(image, QPointF(320 + 150, 240), green));
    EXPECT_FALSE(has_colour_near(image, QPointF(320, 240 + 100), green));
    // The skyline point (100, 240) covers frame pixel [100, 101) x [240, 241).
    EXPECT_TRUE(has_colour_near(image, QPointF(100.5, 240.5), green));
    EXPECT_EQ(image.pixelColor(100, 240), green);
  }
}

TEST(SkylineOverlay, RefusedEstimateIsRedWithItsReason) {
  AttitudePanel panel;
  auto e = with_ellipse(kOriginNs, 319.5, 239.5, 150, 100, 0);
  e.valid = 0;
  e.reason = "skyline: residual 0.52 deg > 0.34 deg";
  panel.addEstimate(e);
  const QImage image = paint_overlay(*panel.makeSkylineOverlay(), omni_frame(kOriginNs));
  const QColor red = gsattitude::skyline_colour(false);
  for (int th = 0; th < 360; th += 30)
    EXPECT_TRUE(has_colour_near(image, ellipse_point(e, th), red));
  EXPECT_EQ(count_colour(image, gsattitude::skyline_colour(true)), 0);
  // The reason is written in red along the bottom, on a dark band.
  const QImage bottom = image.copy(0, 440, 640, 40);
  EXPECT_GT(count_colour(bottom, red), 20);
  EXPECT_EQ(bottom.pixelColor(630, 30).red(), bottom.pixelColor(630, 30).green());
  EXPECT_LT(bottom.pixelColor(630, 30).red(), kBackground.red());
}

TEST(SkylineOverlay, UsesTheEstimateOfTheFrameOnScreenAndNothingFarOrOfAnotherCamera) {
  AttitudePanel panel;
  // 2 s of 15 Hz estimates, each with a semi-axis 5 px longer than the one before.
  std::vector<protocol::AttitudeEstimate> sent;
  for (int k = 0; k < 30; ++k) {
    sent.push_back(
        with_ellipse(kOriginNs + k * 200 * kMsNs / 3, 319.5, 239.5, 60 + 5 * k, 60 + 5 * k, 0));
    panel.addEstimate(sent.back());
  }
  const auto overlay = panel.makeSkylineOverlay();
  const QColor green = gsattitude::skyline_colour(true);
  // The thumbnail of frame 12 (10 ms off, as a rounding would be): frame 12's circle only.
  QImage image = paint_overlay(*overlay, omni_frame(sent[12].stamp_ns + 10 * kMsNs));
  EXPECT_TRUE(has_colour_near(image, ellipse_point(sent[12], 0), green));
  EXPECT_FALSE(has_colour_near(image, ellipse_point(sent[11], 0), green));
  EXPECT_FALSE(has_colour_near(image, ellipse_point(sent[13], 0), green));
  // 0.4 s after the newest: still drawn (the newest); 0.6 s: nothing.
  image = paint_overlay(*overlay, omni_frame(sent.back().stamp_ns + 400 * kMsNs));
  EXPECT_TRUE(has_colour_near(image, ellipse_point(sent.back(), 90), green));
  image = paint_overlay(*overlay, omni_frame(sent.back().stamp_ns + 600 * kMsNs));
  EXPECT_EQ(count_colour(image, kBackground), 640 * 480);
  // Another camera's picture: nothing.
  image = paint_overlay(*overlay, omni_frame(sent[12].stamp_ns, "cam_left"));
  EXPECT_EQ(count_colour(image, kBackground), 640 * 480);
}

TEST(AttitudePanel, ClearForgetsEverythingAndAStampBackStartsAgain) {
  AttitudePanel panel;
  { const KnownErrorFlight f(panel); }
  panel.flush();
  const auto overlay = panel.makeSkylineOverlay();
  ASSERT_FALSE(panel.recentEstimates()->empty());
  panel.clear();
  EXPECT_TRUE(panel.chart(Axis::roll).series("vision")->empty());
  EXPECT_TRUE(panel.chart(Axis::yaw).series("onboard")->empty());
  EXPECT_EQ(panel.chart(Axis::roll).lineSeries("vision")->count(), 0);
  EXPECT_EQ(panel.table().frames, 0u);
  EXPECT_FALSE(panel.table().axis(Axis::roll).vs_onboard);
  EXPECT_TRUE(panel.table().last_reason.isEmpty());
  EXPECT_FALSE(panel.yawOffsetDeg());
  EXPECT_EQ(panel.estimatesReceived(), 0u);
  EXPECT_TRUE(panel.recentEstimates()->empty());
  EXPECT_EQ(panel.tableWidget()->item(0, 0)->text(), "-");
  EXPECT_EQ(panel.chart(Axis::yaw).view()->chart()->title(), "Yaw (deg)");
  // The overlay (sharing the ring) draws nothing now.
  EXPECT_EQ(
      count_colour(paint_overlay(*overlay, omni_frame(kOriginNs + 9 * 1'000 * kMsNs)), kBackground),
      640 * 480);

  // A new stream: a new time origin and a new yaw offset.
  panel.addVehicleState(state_at(50));
  panel.addEstimate(estimate_at(50.01, 0, 0, -5));
  panel.addVehicleState(state_at(50.05));
  EXPECT_EQ(panel.chartTime(state_at(50).stamp_ns), 0.0);
  ASSERT_TRUE(panel.yawOffsetDeg());
  EXPECT_NEAR(*panel.yawOffsetDeg(), wrap_deg(onboard_yaw_deg(50.01)) + 5, 1e-3);
  // The source restarting (stamps 50 s back) clears by itself.
  panel.addEstimate(estimate_at(0, 0, 0, 0));
  EXPECT_EQ(panel.estimatesReceived(), 1u);
  EXPECT_EQ(panel.statesReceived(), 0u);
  EXPECT_FALSE(panel.yawOffsetDeg());
}

// The real agent flying the simulator's manual scenario (roll doublets to +-25 deg): vision
// follows the truth to well under a degree, and the thumbnail of the omni camera gets the
// skyline of its own frame: the horizon circle, ~159 px round the image centre.
TEST(AttitudePanelRealAgent, VisionFollowsTheTruthAndTheSkylineIsDrawn) {
  TestFiles files;
  ASSERT_TRUE(files.ok()) << files.error().toStdString();
  AgentProcess agent(files.keyFile(), {"--source", "sim", "--scenario", "manual"});
  ASSERT_NE(agent.port(), 0) << agent.output().toStdString();

  AttitudePanel panel;
  gslive::ThumbnailView view;
  view.resize(640, 480);
  view.setCamera("cam_omni");
  view.addOverlay(panel.makeSkylineOverlay());
  gslink::LinkWorker worker;
  QObject::connect(&worker, &gslink::LinkWorker::attitudeEstimateReceived, &panel,
                   &AttitudePanel::addEstimate);
  QObject::connect(&worker, &gslink::LinkWorker::vehicleStateReceived, &panel,
                   &AttitudePanel::addVehicleState);
  QObject::connect(&worker, &gslink::LinkWorker::thumbnailReceived, &view,
                   &gslive::ThumbnailView::showThumbnail);
  ASSERT_EQ(worker.connectTo(QStringLiteral("127.0.0.1:%1").arg(agent.port()), files.keyFile()),
            QString());
  // ~4 s of the 15 Hz omni camera.
  ASSERT_TRUE(wait_until([&] { return panel.estimatesReceived() >= 60; }, 30000))
      << panel.estimatesReceived() << " estimates\n"
      << agent.output().toStdString();
  panel.flush();
  const auto& table = panel.table();
  const auto& roll = table.axis(Axis::roll).vs_truth;
  const auto& pitch = table.axis(Axis::pitch).vs_truth;
  ASSERT_TRUE(roll && pitch) << agent.output().toStdString();
  EXPECT_GE(roll->samples, 40u);
  EXPECT_LT(roll->rmse, 1.0);
  EXPECT_LT(pitch->rmse, 1.0);
  EXPECT_GE(table.validPercent(), 90.0) << table.last_reason.toStdString();
  // Against the onboard EKF (noise, bias, latency): a few tenths of a degree, not degrees.
  ASSERT_TRUE(table.axis(Axis::roll).vs_onboard);
  EXPECT_LT(table.axis(Axis::roll).vs_onboard->rmse, 3.0);
  ASSERT_TRUE(panel.yawOffsetDeg());

  // A thumbnail whose frame has an estimate (the two travel separately).
  const auto* overlay_estimate = [&]() -> const protocol::AttitudeEstimate* {
    const protocol::AttitudeEstimate* found = nullptr;
    wait_until(
        [&] {
          if (!view.hasFrame()) return false;
          found = panel.recentEstimates()->closest(view.frame().info.stamp_ns,
                                                   SkylineOverlay::kMaxStampDiffNs);
          return found != nullptr;
        },
        10000);
    return found;
  }();
  ASSERT_NE(overlay_estimate, nullptr) << agent.output().toStdString();
  const protocol::AttitudeEstimate e = *overlay_estimate;  // copied: the ring moves on
  // The same stamp, or a frame period or two off when the thumbnail came before its estimate
  // or the loop skipped that frame under load.
  EXPECT_LE(std::abs(e.stamp_ns - view.frame().info.stamp_ns), 140 * kMsNs);
  EXPECT_TRUE(e.valid) << e.reason;
  // The horizon circle (r = 159 px level) moves off centre and stretches as the vehicle tilts.
  EXPECT_NEAR(e.ellipse_cx_px, 319.5, 120);
  EXPECT_NEAR(e.ellipse_cy_px, 239.5, 120);
  EXPECT_NEAR(e.ellipse_a_px, 159, 60);
  EXPECT_NEAR(e.ellipse_b_px, 159, 60);
  EXPECT_GE(e.skyline.size(), 40u);
  // On screen: the ellipse in the overlay's green over the real picture.
  QImage shown(640, 480, QImage::Format_RGB32);
  view.render(&shown);
  int on = 0, in_picture = 0;
  for (int th = 0; th < 360; th += 10) {
    const QPointF p = ellipse_point(e, th);
    if (!QRectF(1, 1, 638, 478).contains(p)) continue;  // clipped at the picture's edge
    ++in_picture;
    on += has_colour_near(shown, p, gsattitude::skyline_colour(true)) ? 1 : 0;
  }
  EXPECT_GE(in_picture, 18);
  EXPECT_EQ(on, in_picture) << "points on the ellipse drawn green";
}

}  // namespace
}  // namespace vireo::gstest
