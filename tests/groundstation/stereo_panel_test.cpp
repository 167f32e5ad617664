// The stereo panel: the reference transform (the onboard/truth state moved into the stereo
// odometry's level heading frame), the error table on crafted streams with known errors, invalid
// frames counted but not plotted, the window, clear(), and the real agent's stereo-survey flight.
#include <gtest/gtest.h>

#include <QLabel>
#include <QLineSeries>
#include <QPen>
#include <QTableWidget>

#include <cmath>
#include <iostream>
#include <numbers>

#include "agent_process.h"
#include "link/link_worker.h"
#include "stereo/stereo_panel.h"
#include "stereo/stereo_reference.h"
#include "test_files.h"
#include "wait.h"

namespace vireo::gstest {
namespace {

using gsstereo::LevelPose;
using gsstereo::NedPose;
using gsstereo::Plot;
using gsstereo::StartFrame;
using gsstereo::StereoPanel;

constexpr double kPi = std::numbers::pi;
constexpr double kRad = kPi / 180.0;

TEST(StereoReference, StartHeadingOf90DegTurnsNorthingIntoMinusYAndEastingIntoX) {
  // Facing east at the start: north is to the left (-y), east ahead (+x).
  const StartFrame start{NedPose{10, 20, 90 * kRad}, LevelPose{}};
  const LevelPose north = gsstereo::reference_in_stereo_frame(start, {11, 20, 90 * kRad});
  EXPECT_NEAR(north.x_m, 0.0, 1e-12);
  EXPECT_NEAR(north.y_m, -1.0, 1e-12);
  const LevelPose east = gsstereo::reference_in_stereo_frame(start, {10, 22, 100 * kRad});
  EXPECT_NEAR(east.x_m, 2.0, 1e-12);
  EXPECT_NEAR(east.y_m, 0.0, 1e-12);
  EXPECT_NEAR(east.yaw_rad, 10 * kRad, 1e-12);  // yaw since the start
  // Facing north: the identity; facing south: north is behind.
  const LevelPose ahead =
      gsstereo::reference_in_stereo_frame({NedPose{0, 0, 0}, LevelPose{}}, {3, -4, 0});
  EXPECT_NEAR(ahead.x_m, 3.0, 1e-12);
  EXPECT_NEAR(ahead.y_m, -4.0, 1e-12);
  const LevelPose behind =
      gsstereo::reference_in_stereo_frame({NedPose{0, 0, kPi}, LevelPose{}}, {1, 0, kPi});
  EXPECT_NEAR(behind.x_m, -1.0, 1e-12);
  EXPECT_NEAR(behind.y_m, 0.0, 1e-12);
  EXPECT_NEAR(behind.yaw_rad, 0.0, 1e-12);
}

TEST(StereoReference, YawIsRelativeToTheStartAcrossPlusMinus180) {
  const StartFrame start{NedPose{0, 0, 170 * kRad}, LevelPose{}};
  EXPECT_NEAR(gsstereo::reference_in_stereo_frame(start, {0, 0, -170 * kRad}).yaw_rad, 20 * kRad,
              1e-12);
  EXPECT_NEAR(gsstereo::reference_in_stereo_frame(start, {0, 0, 160 * kRad}).yaw_rad, -10 * kRad,
              1e-12);
  EXPECT_NEAR(gsstereo::wrap_pi(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(gsstereo::wrap_pi(-kPi), -kPi, 1e-12);
}

TEST(StereoReference, StartsAtTheStereoPoseWhenJoiningAFlightUnderWay) {
  // The stereo had flown to (1, 2) and turned 90 deg right before the ground station saw it: one
  // metre ahead in the start heading is one metre along the stereo frame's y.
  const StartFrame start{NedPose{5, 5, 0}, LevelPose{1, 2, 90 * kRad}};
  const LevelPose p = gsstereo::reference_in_stereo_frame(start, {6, 5, 5 * kRad});
  EXPECT_NEAR(p.x_m, 1.0, 1e-12);
  EXPECT_NEAR(p.y_m, 3.0, 1e-12);
  EXPECT_NEAR(p.yaw_rad, 95 * kRad, 1e-12);
  const LevelPose at_start = gsstereo::reference_in_stereo_frame(start, start.reference);
  EXPECT_NEAR(at_start.x_m, 1.0, 1e-12);
  EXPECT_NEAR(at_start.y_m, 2.0, 1e-12);
  EXPECT_NEAR(at_start.yaw_rad, 90 * kRad, 1e-12);
}

TEST(StereoReference, InterpolatesYawAlongTheShorterArc) {
  const NedPose p = gsstereo::interpolate({0, 10, 170 * kRad}, {2, 20, -150 * kRad}, 0.25);
  EXPECT_NEAR(p.north_m, 0.5, 1e-12);
  EXPECT_NEAR(p.east_m, 12.5, 1e-12);
  EXPECT_NEAR(p.yaw_rad, 180 * kRad - 2 * kPi, 1e-12);  // 170 + 10 deg, wrapped to -180
}

// A crafted flight: 10 s of states at 20 Hz from stamp 1 s on; north at 0.5 m/s, yaw turning
// from 90 deg at 2 deg/s; truth altitude 5.0 m, onboard 5.3 m and 1 m further east (an offset
// the start removes). Stereo frames at 10 Hz, 25 ms after a state: height 5.1 m; x, y, yaw the
// truth's reference plus +0.05 m, -0.02 m, +0.5 deg from the second frame on; every tenth frame
// (k = 5, 15, ...) invalid, and k = 7, 17, ... valid without motion.
constexpr std::int64_t kBaseNs = 1'000'000'000;
constexpr std::int64_t kStateNs = 50'000'000;
constexpr std::int64_t kFrameNs = 100'000'000;
constexpr std::int64_t kFrameOffsetNs = 25'000'000;
const char* const kReason = "stereo: 3 matches (5/9 corners), need 15";

NedPose truth_at(double t_s) {
  return {0.5 * t_s, 0.0, (90 + 2 * t_s) * kRad};
}

protocol::VehicleState crafted_state(int n) {
  const double t = n * 0.05;
  const NedPose p = truth_at(t);
  protocol::VehicleState s;
  s.stamp_ns = kBaseNs + n * kStateNs;
  s.truth.valid = 1;
  s.truth.north_m = static_cast<float>(p.north_m);
  s.truth.east_m = static_cast<float>(p.east_m);
  s.truth.yaw_rad = static_cast<float>(p.yaw_rad);
  s.truth.down_m = -5.0f;
  s.onboard = s.truth;
  s.onboard.east_m += 1.0f;
  s.onboard.down_m = -5.3f;
  return s;
}

protocol::StereoEstimate crafted_frame(int k) {
  const double t = k * 0.1 + 0.025;
  const StartFrame start{truth_at(0.025), LevelPose{}};
  const LevelPose ref = gsstereo::reference_in_stereo_frame(start, truth_at(t));
  const bool offset = k > 0;
  protocol::StereoEstimate e;
  e.stamp_ns = kBaseNs + k * kFrameNs + kFrameOffsetNs;
  e.valid = k % 10 != 5;
  e.motion_valid = e.valid && k % 10 != 7;
  if (!e.valid) e.reason = kReason;
  e.height_m = e.valid ? 5.1f : 0.0f;
  e.x_m = static_cast<float>(ref.x_m + (offset ? 0.05 : 0));
  e.y_m = static_cast<float>(ref.y_m - (offset ? 0.02 : 0));
  e.yaw_rad = static_cast<float>(ref.yaw_rad + (offset ? 0.5 * kRad : 0));
  e.matches = static_cast<std::uint16_t>(200 + k);
  e.inliers = static_cast<std::uint16_t>(150 + k);
  e.residual_m = 0.01f;
  return e;
}

// Feeds the crafted flight in stamp order: states 0..200, frames 0..98.
void feed_crafted(StereoPanel& panel) {
  int k = 0;
  for (int n = 0; n <= 200; ++n) {
    panel.addVehicleState(crafted_state(n));
    while (k <= 98 && crafted_frame(k).stamp_ns < kBaseNs + (n + 1) * kStateNs) {
      panel.addEstimate(crafted_frame(k++));
    }
  }
}

TEST(StereoPanel, TableOfACraftedFlightHasTheKnownErrors) {
  StereoPanel panel;
  feed_crafted(panel);
  panel.flush();
  EXPECT_EQ(panel.estimatesReceived(), 99u);
  EXPECT_EQ(panel.statesReceived(), 201u);
  ASSERT_TRUE(panel.startStampNs());
  EXPECT_EQ(*panel.startStampNs(), kBaseNs + kFrameOffsetNs);
  // The onboard start is the onboard state interpolated at the first frame (25 ms, half-way).
  ASSERT_TRUE(panel.onboardStart());
  EXPECT_NEAR(panel.onboardStart()->reference.north_m, 0.0125, 1e-6);
  EXPECT_NEAR(panel.onboardStart()->reference.east_m, 1.0, 1e-6);
  EXPECT_NEAR(panel.onboardStart()->reference.yaw_rad, 90.05 * kRad, 1e-6);

  const gsstereo::StereoTable& t = panel.table();
  // 99 frames: 10 invalid (k = 5, 15, ...), 10 more without motion (k = 7, 17, ...).
  EXPECT_EQ(t.frames, 99u);
  EXPECT_EQ(t.valid, 89u);
  EXPECT_EQ(t.motion_valid, 79u);
  EXPECT_NEAR(*t.validPercent(), 100.0 * 89 / 99, 1e-9);
  EXPECT_NEAR(*t.motionValidPercent(), 100.0 * 79 / 99, 1e-9);

  // Height: 5.1 m against truth 5.0 m and onboard 5.3 m at every valid frame.
  ASSERT_TRUE(t.height_m.vs_truth && t.height_m.vs_onboard);
  EXPECT_EQ(t.height_m.vs_truth->samples, 89u);
  EXPECT_NEAR(t.height_m.vs_truth->bias, 0.1, 1e-6);
  EXPECT_NEAR(t.height_m.vs_truth->mse, 0.01, 1e-6);
  EXPECT_NEAR(t.height_m.vs_onboard->bias, -0.2, 1e-6);
  EXPECT_NEAR(t.height_m.vs_onboard->mse, 0.04, 1e-6);
  EXPECT_NEAR(*t.mean_height_m, 5.1, 1e-6);
  EXPECT_NEAR(*t.heightRmsePercent(t.height_m.vs_truth), 100 * 0.1 / 5.1, 1e-4);

  // x, y, yaw: the offset on 78 of the 79 motion-valid frames (the first is the start itself),
  // the same against onboard (its 1 m east offset falls out with the start) and truth.
  const double share = 78.0 / 79.0;
  for (const auto* e : {&t.x_m.vs_truth, &t.x_m.vs_onboard}) {
    ASSERT_TRUE(*e);
    EXPECT_EQ((*e)->samples, 79u);
    EXPECT_NEAR((*e)->bias, 0.05 * share, 1e-5);
    EXPECT_NEAR((*e)->mse, 0.0025 * share, 1e-6);
    EXPECT_NEAR((*e)->rmse, 0.05 * std::sqrt(share), 1e-5);
  }
  for (const auto* e : {&t.y_m.vs_truth, &t.y_m.vs_onboard}) {
    ASSERT_TRUE(*e);
    EXPECT_NEAR((*e)->bias, -0.02 * share, 1e-5);
    EXPECT_NEAR((*e)->mse, 0.0004 * share, 1e-6);
  }
  for (const auto* e : {&t.yaw_deg.vs_truth, &t.yaw_deg.vs_onboard}) {
    ASSERT_TRUE(*e);
    EXPECT_NEAR((*e)->bias, 0.5 * share, 1e-4);
    EXPECT_NEAR((*e)->mse, 0.25 * share, 1e-4);
  }

  // The latest frame and the last reason.
  EXPECT_TRUE(t.have_latest);
  EXPECT_EQ(t.latest_matches, 298);
  EXPECT_EQ(t.latest_inliers, 248);
  EXPECT_NEAR(t.latest_residual_m, 0.01, 1e-7);
  EXPECT_EQ(t.last_invalid_reason.toStdString(), kReason);
  ASSERT_TRUE(t.last_invalid_t_s);
  EXPECT_NEAR(*t.last_invalid_t_s, 9.525, 1e-9);

  // The widget shows the same numbers.
  const QTableWidget* w = panel.errorTable()->table();
  EXPECT_EQ(w->item(gsstereo::ErrorTable::kHeight, gsstereo::ErrorTable::kMseTruth)->text(),
            QStringLiteral("0.01"));
  EXPECT_EQ(w->item(gsstereo::ErrorTable::kHeight, gsstereo::ErrorTable::kBiasOnboard)->text(),
            QStringLiteral("-0.2"));
  EXPECT_TRUE(w->item(gsstereo::ErrorTable::kHeight, gsstereo::ErrorTable::kRmseTruth)
                  ->text()
                  .contains(QStringLiteral("(1.96%)")));
  EXPECT_FALSE(w->isColumnHidden(gsstereo::ErrorTable::kMseTruth));
  const QString status = panel.errorTable()->status()->text();
  EXPECT_TRUE(status.contains(QStringLiteral("99 frames in the window: valid 89.9 %")))
      << status.toStdString();
  EXPECT_TRUE(status.contains(QString::fromUtf8(kReason))) << status.toStdString();
}

TEST(StereoPanel, PlotsValidFramesOnlyAndTheReferencesFromTheStart) {
  StereoPanel panel;
  feed_crafted(panel);
  panel.flush();
  const auto* height = panel.chart(Plot::height_m).series("stereo");
  const auto* x = panel.chart(Plot::x_m).series("stereo");
  ASSERT_TRUE(height && x);
  EXPECT_EQ(height->points().size(), 89);
  EXPECT_EQ(x->points().size(), 79);
  EXPECT_EQ(panel.chart(Plot::yaw_deg).series("stereo")->points().size(), 79);
  for (const QPointF& p : height->points()) {
    EXPECT_NEAR(p.y(), 5.1, 1e-6);
    // No point at an invalid frame's time (k = 5, 15, ...: t = 0.525, 1.525, ...).
    EXPECT_GT(std::abs(std::remainder(p.x() - 0.525, 1.0)), 0.01) << p.x();
  }
  // Altitude of every state; the references of x, y, yaw from the start point (t = 25 ms, all
  // zero) and then every state after it (50 ms .. 10 s).
  EXPECT_EQ(panel.chart(Plot::height_m).series("truth")->points().size(), 201);
  EXPECT_NEAR(panel.chart(Plot::height_m).series("onboard")->points()[0].y(), 5.3, 1e-6);
  for (const char* source : {"onboard", "truth"}) {
    const auto& px = panel.chart(Plot::x_m).series(source)->points();
    const auto& py = panel.chart(Plot::y_m).series(source)->points();
    const auto& pyaw = panel.chart(Plot::yaw_deg).series(source)->points();
    ASSERT_EQ(px.size(), 201) << source;
    EXPECT_NEAR(px[0].x(), 0.025, 1e-12);
    EXPECT_NEAR(px[0].y(), 0.0, 1e-9);
    EXPECT_NEAR(py[0].y(), 0.0, 1e-9);
    EXPECT_NEAR(pyaw[0].y(), 0.0, 1e-9);
    // Flying north while facing east (90.05 deg at the start): mostly to the left, -y.
    EXPECT_NEAR(py.back().y(), -0.5 * (10 - 0.025) * std::cos(0.05 * kRad), 1e-4) << source;
    EXPECT_NEAR(px.back().y(), 0.5 * (10 - 0.025) * -std::sin(0.05 * kRad), 1e-4) << source;
    EXPECT_NEAR(pyaw.back().y(), 2 * (10 - 0.025), 1e-4) << source;
  }
  // Lines and their styles: truth dashed.
  EXPECT_EQ(panel.chart(Plot::x_m).sources(), (std::vector<QString>{"stereo", "onboard", "truth"}));
  EXPECT_EQ(panel.chart(Plot::x_m).lineSeries("truth")->pen().style(), Qt::DashLine);
  EXPECT_EQ(panel.chart(Plot::x_m).lineSeries("stereo")->count(), 79);
}

TEST(StereoPanel, TableCoversOnlyTheVisibleWindow) {
  StereoPanel panel;
  panel.setWindowSeconds(5);
  feed_crafted(panel);
  panel.flush();
  // The window is [5 s, 10 s]: frames k = 50..98 (t = 5.025 .. 9.825), 5 of them invalid.
  const gsstereo::StereoTable& t = panel.table();
  EXPECT_EQ(t.frames, 49u);
  EXPECT_EQ(t.valid, 44u);
  EXPECT_EQ(t.motion_valid, 39u);
  ASSERT_TRUE(t.x_m.vs_truth);
  EXPECT_EQ(t.x_m.vs_truth->samples, 39u);
  EXPECT_NEAR(t.x_m.vs_truth->bias, 0.05, 1e-5);  // the start frame is out of the window
  EXPECT_NEAR(t.height_m.vs_onboard->mse, 0.04, 1e-6);
  EXPECT_NEAR(panel.chart(Plot::x_m).series("stereo")->points().front().x(), 5.025, 1e-9);
}

TEST(StereoPanel, WithoutTruthTheTruthColumnsAreHidden) {
  StereoPanel panel;
  for (int n = 0; n <= 40; ++n) {
    auto s = crafted_state(n);
    s.truth = {};
    panel.addVehicleState(s);
    if (n % 2 == 0 && n < 40) panel.addEstimate(crafted_frame(n / 2));
  }
  panel.flush();
  EXPECT_FALSE(panel.table().height_m.vs_truth);
  EXPECT_TRUE(panel.table().height_m.vs_onboard);
  EXPECT_FALSE(panel.truthStart());
  EXPECT_EQ(panel.chart(Plot::x_m).series("truth"), nullptr);
  EXPECT_TRUE(panel.errorTable()->table()->isColumnHidden(gsstereo::ErrorTable::kMseTruth));
  EXPECT_FALSE(panel.errorTable()->table()->isColumnHidden(gsstereo::ErrorTable::kMseOnboard));
}

TEST(StereoPanel, StartsAtTheFirstFrameWithAStateBeforeIt) {
  StereoPanel panel;
  // A frame before any state (the link just came up) cannot be tied to the state: skipped.
  panel.addEstimate(crafted_frame(0));
  panel.addVehicleState(crafted_state(1));  // 50 ms
  panel.addVehicleState(crafted_state(2));
  EXPECT_FALSE(panel.startStampNs());
  auto frame = crafted_frame(1);  // 125 ms, between states 2 and 3
  frame.x_m = 4.0f;               // the stereo had already moved: the references start there
  panel.addEstimate(frame);
  EXPECT_FALSE(panel.startStampNs()) << "waits for the state after the frame";
  panel.addVehicleState(crafted_state(3));
  ASSERT_TRUE(panel.startStampNs());
  EXPECT_EQ(*panel.startStampNs(), frame.stamp_ns);
  EXPECT_NEAR(panel.onboardStart()->stereo.x_m, 4.0, 1e-6);
  EXPECT_NEAR(panel.onboardStart()->reference.north_m, 0.5 * 0.125, 1e-6);
  panel.flush();
  const auto& px = panel.chart(Plot::x_m).series("onboard")->points();
  ASSERT_EQ(px.size(), 2);  // the start and state 3
  EXPECT_NEAR(px[0].y(), 4.0, 1e-6);
}

TEST(StereoPanel, ClearForgetsEverythingAndStartsAgain) {
  StereoPanel panel;
  feed_crafted(panel);
  panel.flush();
  panel.clear();
  EXPECT_EQ(panel.estimatesReceived(), 0u);
  EXPECT_FALSE(panel.startStampNs());
  EXPECT_FALSE(panel.onboardStart());
  EXPECT_EQ(panel.table().frames, 0u);
  EXPECT_FALSE(panel.table().height_m.vs_truth);
  EXPECT_FALSE(panel.table().last_invalid_t_s);
  for (Plot p : {Plot::height_m, Plot::x_m, Plot::y_m, Plot::yaw_deg}) {
    for (const QString& source : panel.chart(p).sources()) {
      EXPECT_TRUE(panel.chart(p).series(source)->empty());
      EXPECT_EQ(panel.chart(p).lineSeries(source)->count(), 0);
    }
  }
  EXPECT_EQ(panel.errorTable()->table()->item(0, 0)->text(), QStringLiteral("–"));
  // The same flight again gives the same table (a new origin and a new start).
  feed_crafted(panel);
  panel.flush();
  EXPECT_EQ(panel.table().frames, 99u);
  EXPECT_NEAR(panel.table().x_m.vs_truth->bias, 0.05 * 78 / 79, 1e-5);
}

TEST(StereoPanel, RestartsWhenTheSourceTimeJumpsBack) {
  StereoPanel panel;
  feed_crafted(panel);                      // up to 11 s of source time
  panel.addVehicleState(crafted_state(0));  // 1 s: a new agent
  panel.flush();
  EXPECT_EQ(panel.statesReceived(), 1u);
  EXPECT_EQ(panel.table().frames, 0u);
  EXPECT_FALSE(panel.startStampNs());
  EXPECT_EQ(panel.chart(Plot::height_m).series("truth")->points().size(), 1);
}

// The real agent flying the simulated stereo survey (1.5 m climbing to 3 m in the first seconds,
// flying north), its estimates and states through a LinkWorker into the panel.
TEST(StereoPanelRealAgent, SurveyHeightMatchesTheTruthAndAllLinesArePresent) {
  TestFiles files;
  ASSERT_TRUE(files.ok()) << files.error().toStdString();
  AgentProcess agent(files.keyFile(), {"--source", "sim", "--scenario", "stereo-survey"});
  ASSERT_NE(agent.port(), 0) << agent.output().toStdString();

  StereoPanel panel;
  gslink::LinkWorker worker;
  QObject::connect(&worker, &gslink::LinkWorker::stereoEstimateReceived, &panel,
                   &StereoPanel::addEstimate);
  QObject::connect(&worker, &gslink::LinkWorker::vehicleStateReceived, &panel,
                   &StereoPanel::addVehicleState);
  ASSERT_EQ(worker.connectTo(QStringLiteral("127.0.0.1:%1").arg(agent.port()), files.keyFile()),
            QString());
  // About 6 s of the flight at 15 Hz (the stereo loop may skip frames on a loaded machine).
  ASSERT_TRUE(wait_until([&] { return panel.estimatesReceived() >= 60; }, 40000))
      << "estimates " << panel.estimatesReceived() << ", states " << panel.statesReceived() << "\n"
      << agent.output().toStdString();
  ASSERT_TRUE(wait_until([&] { return panel.statesReceived() >= 60; }, 10000));
  panel.flush();

  const gsstereo::StereoTable& t = panel.table();
  ASSERT_TRUE(t.validPercent());
  EXPECT_GT(*t.validPercent(), 90.0) << t.last_invalid_reason.toStdString();
  ASSERT_TRUE(t.height_m.vs_truth && t.mean_height_m);
  EXPECT_GT(t.height_m.vs_truth->samples, 40u);
  EXPECT_GT(*t.mean_height_m, 1.0);
  EXPECT_LT(*t.heightRmsePercent(t.height_m.vs_truth), 5.0)
      << "RMSE " << t.height_m.vs_truth->rmse << " m at " << *t.mean_height_m << " m";
  ASSERT_TRUE(t.height_m.vs_onboard);
  EXPECT_LT(t.height_m.vs_onboard->rmse, 2.0);  // the onboard EKF's altitude is coarser
  ASSERT_TRUE(panel.startStampNs());
  ASSERT_TRUE(panel.onboardStart() && panel.truthStart());
  for (Plot p : {Plot::x_m, Plot::y_m, Plot::yaw_deg}) {
    for (const char* source : {"stereo", "onboard", "truth"}) {
      const auto* s = panel.chart(p).series(source);
      ASSERT_NE(s, nullptr) << source;
      EXPECT_GE(s->points().size(), 20) << source;
    }
  }
  // Dead-reckoned x, y, yaw follow the truth over these seconds (a few cm, a few tenths of a deg).
  ASSERT_TRUE(t.x_m.vs_truth && t.y_m.vs_truth && t.yaw_deg.vs_truth);
  EXPECT_LT(t.x_m.vs_truth->rmse, 0.5);
  EXPECT_LT(t.y_m.vs_truth->rmse, 0.5);
  EXPECT_LT(t.yaw_deg.vs_truth->rmse, 3.0);
  std::cout << "[ stereo   ] " << t.frames << " frames, valid " << *t.validPercent()
            << " %, height RMSE vs truth " << t.height_m.vs_truth->rmse << " m ("
            << *t.heightRmsePercent(t.height_m.vs_truth) << " %), vs onboard "
            << t.height_m.vs_onboard->rmse << " m; x/y/yaw RMSE vs truth " << t.x_m.vs_truth->rmse
            << " m, " << t.y_m.vs_truth->rmse << " m, " << t.yaw_deg.vs_truth->rmse << " deg\n";
}

}  // namespace
}  // namespace vireo::gstest
