// The Simulator as a whole: event order and rates, determinism, latency of the onboard state,
// external commands, camera poses, and the scenarios' flights.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <algorithm>
#include <optional>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "sim/simulator.h"

namespace vireo::sim {

using sensor::GpsSample;
using sensor::OnboardSample;
using sensor::PanTiltSample;
using sensor::TruthSample;
namespace {

using geometry::deg;
using geometry::rad;

Scenario scenario(const std::string& name) {
  const auto path = std::filesystem::path(VIREO_SCENARIO_DIR) / (name + ".yaml");
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  auto r = parse_scenario(s.str(), path.filename().string());
  if (!r.ok()) ADD_FAILURE() << r.error();
  return r.ok() ? *r : default_scenario();
}

SimulatorOptions no_render(double duration_s, std::uint64_t seed = 1) {
  SimulatorOptions o;
  o.seed = seed;
  o.duration_s = duration_s;
  o.render = false;
  return o;
}

std::string kind_of(const Event& e) {
  if (std::holds_alternative<TruthSample>(e)) return "truth";
  if (std::holds_alternative<OnboardSample>(e)) return "onboard";
  if (std::holds_alternative<GpsSample>(e)) return "gps";
  if (std::holds_alternative<PanTiltSample>(e)) return "pantilt";
  return std::get<CameraFrame>(e).camera;
}

TEST(Simulator, EventsComeInTimestampOrderAtTheirRates) {
  Simulator sim(scenario("manual"), no_render(2.0));
  std::map<std::string, int> count;
  std::int64_t prev = -1;
  std::vector<std::int64_t> omni_stamps;
  while (auto e = sim.next()) {
    const std::int64_t t = event_stamp_ns(*e);
    ASSERT_GE(t, prev);
    ASSERT_LT(t, 2'000'000'000);
    prev = t;
    ++count[kind_of(*e)];
    if (kind_of(*e) == "cam_omni") omni_stamps.push_back(t);
  }
  EXPECT_EQ(count["truth"], 400);
  EXPECT_EQ(count["onboard"], 200);
  EXPECT_EQ(count["gps"], 10);
  EXPECT_EQ(count["pantilt"], 100);
  EXPECT_EQ(count["cam_omni"], 30);
  EXPECT_EQ(count["cam_left"], 30);
  EXPECT_EQ(count["cam_right"], 30);
  EXPECT_EQ(count["cam_track"], 60);
  ASSERT_GE(omni_stamps.size(), 3u);
  EXPECT_EQ(omni_stamps[0], 0);
  EXPECT_EQ(omni_stamps[1], 66'666'667);
  EXPECT_EQ(omni_stamps[2], 133'333'333);
}

TEST(Simulator, SameSeedSameFlightOtherSeedOtherFlight) {
  const Scenario s = scenario("manual");
  Simulator a(s, no_render(5.0, 7)), b(s, no_render(5.0, 7)), c(s, no_render(5.0, 8));
  int n = 0;
  bool differs = false;
  for (;;) {
    auto ea = a.next(), eb = b.next(), ec = c.next();
    ASSERT_EQ(ea.has_value(), eb.has_value());
    if (!ea) break;
    ASSERT_EQ(ea->index(), eb->index());
    if (const auto* t = std::get_if<TruthSample>(&*ea)) {
      const auto& u = std::get<TruthSample>(*eb);
      ASSERT_EQ(t->world_p_m, u.world_p_m);
      ASSERT_EQ(t->world_q_body.coeffs(), u.world_q_body.coeffs());
      if (ec && std::holds_alternative<TruthSample>(*ec)) {
        differs |= std::get<TruthSample>(*ec).world_p_m != t->world_p_m;
      }
      ++n;
    }
    if (const auto* o = std::get_if<OnboardSample>(&*ea)) {
      ASSERT_EQ(o->world_q_body.coeffs(), std::get<OnboardSample>(*eb).world_q_body.coeffs());
    }
  }
  EXPECT_EQ(n, 1000);
  EXPECT_TRUE(differs);
}

TEST(Simulator, RenderedFramesAreDeterministic) {
  Scenario s = scenario("hover-static-target");
  SimulatorOptions o;
  o.seed = 3;
  o.duration_s = 0.2;
  Simulator a(s, o), b(s, o);
  int frames = 0;
  while (auto ea = a.next()) {
    auto eb = b.next();
    ASSERT_TRUE(eb);
    if (const auto* f = std::get_if<CameraFrame>(&*ea)) {
      const auto& g = std::get<CameraFrame>(*eb);
      ASSERT_FALSE(f->image.empty());
      ASSERT_EQ(f->image.type(), CV_8UC3);
      ASSERT_EQ(f->image.cols, s.cameras[f->camera_index].width());
      ASSERT_EQ(cv::norm(f->image, g.image, cv::NORM_INF), 0) << f->camera;
      ++frames;
    }
  }
  EXPECT_EQ(frames, 3 + 3 + 3 + 6);
}

TEST(Simulator, OnboardStateIsTruthDelayedByTheLatency) {
  Scenario s = scenario("manual");
  s.vibration.tone_rad = s.vibration.broadband_rad = 0;
  auto& ob = s.onboard;
  ob.roll_pitch_noise_rad = ob.roll_pitch_bias_rad = ob.yaw_noise_rad = ob.yaw_bias_rad = 0;
  ob.position_noise_m = ob.position_bias_m = ob.velocity_noise_mps = 0;
  ob.latency_s = 0.02;
  Simulator sim(s, no_render(10.0));
  std::map<std::int64_t, TruthSample> truth;
  int compared = 0;
  while (auto e = sim.next()) {
    if (const auto* t = std::get_if<TruthSample>(&*e)) truth[t->stamp_ns] = *t;
    if (const auto* o = std::get_if<OnboardSample>(&*e)) {
      const auto it = truth.find(o->stamp_ns - 20'000'000);
      if (it == truth.end()) continue;
      EXPECT_LT((o->world_p_m - it->second.world_p_m).norm(), 1e-9);
      EXPECT_LT(o->world_q_body.angularDistance(it->second.world_q_body), 1e-9);
      // ...and not the current truth: the vehicle moves in 20 ms.
      ++compared;
    }
  }
  EXPECT_GT(compared, 900);
}

TEST(Simulator, OnboardAttitudeErrorsMatchTheModel) {
  const Scenario s = scenario("manual");
  Simulator sim(s, no_render(60.0, 2));
  std::map<std::int64_t, TruthSample> truth;
  double sum2_roll = 0, sum2_yaw = 0;
  int n = 0;
  while (auto e = sim.next()) {
    if (const auto* t = std::get_if<TruthSample>(&*e)) truth[t->stamp_ns] = *t;
    if (const auto* o = std::get_if<OnboardSample>(&*e)) {
      const auto it = truth.find(o->stamp_ns - 20'000'000);
      if (it == truth.end()) continue;
      const auto eo = geometry::euler_from_rotation(o->world_q_body.toRotationMatrix());
      const auto et = geometry::euler_from_rotation(it->second.world_q_body.toRotationMatrix());
      sum2_roll += std::pow(eo.roll_rad - et.roll_rad, 2);
      sum2_yaw += std::pow(geometry::wrap_pi(eo.yaw_rad - et.yaw_rad), 2);
      ++n;
    }
  }
  // One 60 s run sees only part of the slow drift: the RMS is of the order of the model's sigma.
  const double roll_rms = deg(std::sqrt(sum2_roll / n)), yaw_rms = deg(std::sqrt(sum2_yaw / n));
  RecordProperty("onboard_roll_rms_deg", std::to_string(roll_rms));
  RecordProperty("onboard_yaw_rms_deg", std::to_string(yaw_rms));
  EXPECT_GT(roll_rms, 0.05);
  EXPECT_LT(roll_rms, 1.0);
  EXPECT_GT(yaw_rms, 0.1);
  EXPECT_LT(yaw_rms, 3.0);
}

TEST(Simulator, PanTiltFollowsCommandsFromOutside) {
  Simulator sim(scenario("hover-static-target"), no_render(4.0));
  bool commanded = false;
  PanTiltSample last;
  double max_rate = 0, prev_pan = 0;
  std::int64_t prev_t = -1;
  while (auto e = sim.next()) {
    if (!commanded && event_stamp_ns(*e) >= 500'000'000) {
      sim.command_pantilt(255, 0);  // pan +90, tilt -30 (up)
      commanded = true;
    }
    if (const auto* p = std::get_if<PanTiltSample>(&*e)) {
      if (prev_t >= 0)
        max_rate = std::max(max_rate, (p->pan_rad - prev_pan) / ((p->stamp_ns - prev_t) * 1e-9));
      prev_pan = p->pan_rad;
      prev_t = p->stamp_ns;
      last = *p;
    }
  }
  EXPECT_NEAR(deg(last.pan_rad), 90, 0.01);
  EXPECT_NEAR(deg(last.tilt_rad), -30, 0.01);
  EXPECT_EQ(last.pan_cmd, 255);
  EXPECT_EQ(last.tilt_cmd, 0);
  EXPECT_LE(deg(max_rate), 120 + 1e-6);
  EXPECT_GT(deg(max_rate), 119);
}

TEST(Simulator, HeadingCommandTurnsTheVehicleAndReleaseReturnsToThePilot) {
  Simulator sim(scenario("hover-static-target"), no_render(20.0));
  sim.command_heading(rad(120));
  double yaw_at_8 = 0, yaw_end = 0;
  bool released = false;
  while (auto e = sim.next()) {
    const std::int64_t t = event_stamp_ns(*e);
    if (const auto* s = std::get_if<TruthSample>(&*e)) {
      const double yaw = geometry::euler_from_rotation(s->world_q_body.toRotationMatrix()).yaw_rad;
      if (t == 8'000'000'000) yaw_at_8 = yaw;
      yaw_end = yaw;
    }
    if (!released && t >= 10'000'000'000) {
      sim.release_heading();
      released = true;
    }
  }
  EXPECT_NEAR(deg(yaw_at_8), 120, 0.5);
  EXPECT_NEAR(deg(yaw_end), 0, 0.5);  // the hover pilot's heading again
}

TEST(Simulator, CameraPosesFollowTheRig) {
  Scenario s = scenario("hover-static-target");
  s.vibration.tone_rad = s.vibration.broadband_rad = 0;
  s.wind.gust_sigma_mps = 0;
  s.wind.mean_ned_mps.setZero();
  Simulator sim(s, no_render(1.0));
  while (auto e = sim.next()) {
    const auto* f = std::get_if<CameraFrame>(&*e);
    if (!f || f->stamp_ns != 0) continue;
    const geometry::Mat3 R = f->world_T_camera.rotation();
    const geometry::Vec3 c = f->world_T_camera.translation();
    if (f->camera == "cam_left" || f->camera == "cam_right") {
      EXPECT_TRUE(R.col(2).isApprox(geometry::Vec3::UnitZ(), 1e-9));   // looks down
      EXPECT_TRUE(R.col(1).isApprox(-geometry::Vec3::UnitX(), 1e-9));  // image top = north
      EXPECT_NEAR(c.z(), -15 + 0.20, 1e-9);
      EXPECT_NEAR(c.y(), f->camera == "cam_left" ? -0.05 : 0.05, 1e-9);
    }
    if (f->camera == "cam_omni") {
      EXPECT_TRUE(R.isApprox(geometry::Mat3::Identity(), 1e-9));
      EXPECT_NEAR(c.z(), -15 + 0.30, 1e-9);
    }
    if (f->camera == "cam_track") {
      const geometry::Vec3 z = R.col(2);  // 45 deg down, ahead
      EXPECT_NEAR(deg(std::atan2(z.z(), z.x())), 45, 1e-6);
      EXPECT_NEAR(z.y(), 0, 1e-9);
    }
  }
}

TEST(Simulator, ManualScenarioFliesTheStrongMovements) {
  Simulator sim(scenario("manual"), no_render(30.0));
  double max_roll = 0, min_roll = 0, max_pitch = 0, min_pitch = 0, turned = 0, prev_yaw = 0;
  while (auto e = sim.next()) {
    if (const auto* s = std::get_if<TruthSample>(&*e)) {
      const auto a = geometry::euler_from_rotation(s->world_q_body.toRotationMatrix());
      max_roll = std::max(max_roll, deg(a.roll_rad));
      min_roll = std::min(min_roll, deg(a.roll_rad));
      max_pitch = std::max(max_pitch, deg(a.pitch_rad));
      min_pitch = std::min(min_pitch, deg(a.pitch_rad));
      turned += std::abs(geometry::wrap_pi(a.yaw_rad - prev_yaw));
      prev_yaw = a.yaw_rad;
    }
  }
  RecordProperty("roll_deg", std::to_string(min_roll) + ".." + std::to_string(max_roll));
  RecordProperty("pitch_deg", std::to_string(min_pitch) + ".." + std::to_string(max_pitch));
  EXPECT_GT(max_roll, 23);
  EXPECT_LT(max_roll, 27);
  EXPECT_LT(min_roll, -23);
  EXPECT_GT(min_roll, -27);
  EXPECT_GT(max_pitch, 13.5);
  EXPECT_LT(max_pitch, 16.5);
  EXPECT_LT(min_pitch, -13.5);
  EXPECT_GT(min_pitch, -16.5);
  EXPECT_GT(deg(turned), 360);
}

TEST(Simulator, StereoSurveyStaysBetweenOneAndTenMetres) {
  const Scenario s = scenario("stereo-survey");
  Simulator sim(s, no_render(60.0));
  double min_h = 1e9, max_h = 0, dist = 0;
  geometry::Vec3 prev = s.start_world_p_m;
  while (auto e = sim.next()) {
    if (const auto* t = std::get_if<TruthSample>(&*e)) {
      // Height of the stereo pair above the ground plane (z = 0).
      const double h = -(t->world_p_m.z() + 0.20);
      min_h = std::min(min_h, h);
      max_h = std::max(max_h, h);
      dist += (t->world_p_m - prev).norm();
      prev = t->world_p_m;
    }
  }
  RecordProperty("height_range_m", std::to_string(min_h) + ".." + std::to_string(max_h));
  RecordProperty("distance_m", std::to_string(dist));
  EXPECT_GE(min_h, 1.0);
  EXPECT_LE(max_h, 10.0);
  EXPECT_GT(max_h - min_h, 5.0);
  EXPECT_GT(dist, 40.0);
}

TEST(Simulator, WaypointScenarioFliesTheRectangle) {
  const Scenario s = scenario("waypoints");
  Simulator sim(s, no_render(120.0));
  std::vector<double> closest(s.waypoints.waypoints.size(), 1e9);
  while (auto e = sim.next()) {
    if (const auto* t = std::get_if<TruthSample>(&*e)) {
      for (std::size_t i = 0; i < closest.size(); ++i) {
        closest[i] =
            std::min(closest[i], (t->world_p_m - s.waypoints.waypoints[i].world_p_m).norm());
      }
    }
  }
  for (std::size_t i = 0; i < closest.size(); ++i) EXPECT_LT(closest[i], 1.0) << i;
}

TEST(Simulator, VanDrivesItsLoopForTheTrackingCamera) {
  const Scenario s = scenario("track-van");
  Simulator sim(s, no_render(1.0));
  const auto a = sim.targets_at(0), b = sim.targets_at(2'000'000'000);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].kind, TargetKind::van);
  EXPECT_NEAR((b[0].world_p_m - a[0].world_p_m).norm(), 8, 1e-6);  // straight side at 4 m/s
  EXPECT_NEAR(a[0].world_p_m.x(), 20, 1e-9);                       // ahead of the vehicle...
  EXPECT_NEAR(a[0].world_p_m.y(), 0, 1e-9);                        // ...straight ahead
  EXPECT_NEAR(deg(a[0].yaw_rad), 90, 1e-6);                        // driving east
}

}  // namespace
}  // namespace vireo::sim

namespace vireo::sim {
namespace {

// Centroid of the mark's white cross near `px` (bright, unsaturated pixels), or nullopt.
std::optional<Eigen::Vector2d> white_centroid(const cv::Mat& img, const Eigen::Vector2d& px,
                                              int r) {
  double sx = 0, sy = 0, n = 0;
  for (int y = std::max(0, int(px.y()) - r); y < std::min(img.rows, int(px.y()) + r); ++y) {
    for (int x = std::max(0, int(px.x()) - r); x < std::min(img.cols, int(px.x()) + r); ++x) {
      const cv::Vec3b c = img.at<cv::Vec3b>(y, x);
      const int lo = std::min({c[0], c[1], c[2]}), hi = std::max({c[0], c[1], c[2]});
      if (lo > 170 && hi - lo < 40) {
        sx += x;
        sy += y;
        ++n;
      }
    }
  }
  if (n < 10) return std::nullopt;
  return Eigen::Vector2d(sx / n, sy / n);
}

// The mark seen by the rig where the pinhole model (camera::PinholeCamera) of that camera, at the
// frame's true pose, puts its centre: checks T_BS, the pan-tilt kinematics and the stamps together.
TEST(Simulator, AGroundMarkAppearsWhereThePinholeModelPutsIt) {
  Scenario s = scenario("hover-static-target");
  s.vibration.tone_rad = s.vibration.broadband_rad = 0;
  s.wind = {};
  s.start_world_p_m = {0, 0, -10};
  s.hover.world_p_m = s.start_world_p_m;
  s.targets = {TargetSpec{}, TargetSpec{}};
  s.targets[0].world_p_m = {0.6, 0.3, 0};  // under the stereo pair, off-centre
  s.targets[0].yaw_rad = 0.3;
  // Ahead, for cam_track at 45 deg down: 14 m away, so the cross's perspective (the near arm
  // looks bigger) moves its white centroid by less than 0.4 px.
  s.targets[1].world_p_m = {10.0, -0.5, 0};
  for (auto& c : s.cameras) c.noise_sigma = 0;
  SimulatorOptions o;
  o.duration_s = 0.1;
  Simulator sim(s, o);
  int checked = 0;
  std::map<std::string, double> worst;
  while (auto e = sim.next()) {
    const auto* f = std::get_if<CameraFrame>(&*e);
    if (!f || f->camera == "cam_omni") continue;
    const CameraSpec& spec = s.cameras[f->camera_index];
    const geometry::Vec3 mark =
        f->camera == "cam_track" ? s.targets[1].world_p_m : s.targets[0].world_p_m;
    const auto px = spec.pinhole.project(f->world_T_camera.inverse() * mark);
    ASSERT_TRUE(px.has_value()) << f->camera;
    ASSERT_TRUE(spec.pinhole.contains(*px)) << f->camera << " " << px->transpose();
    const auto seen = white_centroid(f->image, *px, f->camera == "cam_track" ? 60 : 40);
    ASSERT_TRUE(seen.has_value()) << f->camera;
    EXPECT_LT((*seen - *px).norm(), 1.5)
        << f->camera << ": model " << px->transpose() << ", image " << seen->transpose();
    worst[f->camera] = std::max(worst[f->camera], (*seen - *px).norm());
    ++checked;
  }
  for (const auto& [cam, err] : worst)
    std::printf("[ figures  ] %s: mark centre within %.2f px\n", cam.c_str(), err);
  EXPECT_EQ(checked, 2 + 2 + 3);  // 0.1 s: two stereo pairs and three tracking frames
}

}  // namespace
}  // namespace vireo::sim
