// The simulator's camera effects (sim/camera_effects.h): the auto-exposure loop against its
// closed-form response, swings, the stereo pair's gain difference, motion-blur sampling, the
// scenario keys (and their errors), and neutral values leaving the frames byte-identical.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "sim/camera_effects.h"
#include "sim/simulator.h"

namespace vireo::sim {
namespace {

std::string read_scenario(const std::string& name) {
  std::ifstream in(std::filesystem::path(VIREO_SCENARIO_DIR) / (name + ".yaml"));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Scenario parse(const std::string& text) {
  auto r = parse_scenario(text, "t.yaml");
  if (!r.ok()) ADD_FAILURE() << r.error();
  return r.ok() ? *r : default_scenario();
}

/// The stereo survey with only the cameras named kept (rendering is the cost here).
Scenario survey_with(const std::string& cameras_yaml) {
  std::string text = read_scenario("stereo-survey");
  text = text.substr(0, text.find("cameras:"));
  return parse(text + "cameras:\n  cam_omni: {enabled: false}\n  cam_track: {enabled: false}\n" +
               cameras_yaml);
}

double grey_mean(const cv::Mat& img) {
  const cv::Scalar m = cv::mean(img);
  return (m[0] + m[1] + m[2]) / 3;
}

/// A still hover at `height_m` in calm air, the stereo pair only, `baseline_m` apart.
Scenario hover_with(double height_m, double baseline_m, const std::string& cameras_yaml) {
  std::ostringstream t;
  t << "name: t\ndescription: hover\nwind: {mean_ned_mps: [0, 0, 0], gust_sigma_mps: 0}\n"
       "vibration: {tone_deg: 0, broadband_deg: 0}\n"
       "vehicle: {position_ned_m: [0, 0, "
    << -height_m << "]}\npilot: {mode: hover}\ncameras:\n  stereo_baseline_m: " << baseline_m
    << "\n  cam_omni: {enabled: false}\n  cam_track: {enabled: false}\n"
    << cameras_yaml;
  return parse(t.str());
}

/// Mean grey level of every frame of `camera`, in order.
std::vector<double> frame_means(const Scenario& s, const std::string& camera, double duration_s) {
  SimulatorOptions o;
  o.duration_s = duration_s;
  Simulator sim(s, o);
  std::vector<double> means;
  while (auto e = sim.next()) {
    if (const auto* f = std::get_if<CameraFrame>(&*e); f && f->camera == camera) {
      means.push_back(grey_mean(f->image));
    }
  }
  return means;
}

TEST(AutoExposure, FollowsTheClosedFormResponseWithItsLagAndOvershoot) {
  // A scene twice as bright as the target, no clipping: m[k] = e[k] * 2 * target.
  for (const double gain : {0.25, 0.4, 0.5}) {
    AutoExposureParams p;
    p.enabled = true;
    p.target = 100;
    p.loop_gain = gain;
    p.delay_frames = 1;
    AutoExposure ae(p);
    std::vector<double> x = {std::log(2.0), std::log(2.0)};  // log(m / target)
    for (int k = 2; k < 40; ++k) x.push_back(x[k - 1] - gain * x[k - 2]);
    int settled = -1;
    double lowest = 10;
    std::printf("AE loop_gain %.2f, delay 1, mean/target:", gain);
    for (int k = 0; k < 40; ++k) {
      const double m = ae.exposure() * 200;
      ASSERT_NEAR(m / 100, std::exp(x[static_cast<std::size_t>(k)]), 1e-9) << "frame " << k;
      if (k < 12) std::printf(" %.3f", m / 100);
      lowest = std::min(lowest, m / 100);
      if (std::abs(m / 100 - 1) >= 0.05) settled = -1;
      if (std::abs(m / 100 - 1) < 0.05 && settled < 0) settled = k;
      ae.measured(m);
    }
    std::printf("; lowest %.3f, within 5 %% from frame %d\n", lowest, settled);
    EXPECT_NEAR(ae.exposure() * 200, 100, 0.5);
    if (gain == 0.25) {
      EXPECT_GE(lowest, 0.999);  // critically damped: no overshoot
    } else if (gain == 0.4) {
      EXPECT_NEAR(lowest, 0.920, 0.001);  // 8 % under
      EXPECT_EQ(settled, 7);
    } else {
      EXPECT_NEAR(lowest, 0.841, 0.001);
    }
  }
  // Without delay it is first order: x[k+1] = (1 - g) x[k].
  AutoExposureParams p;
  p.enabled = true;
  p.loop_gain = 0.5;
  p.delay_frames = 0;
  p.target = 100;
  AutoExposure ae(p);
  ae.measured(200);
  EXPECT_NEAR(ae.exposure(), std::pow(0.5, 0.5), 1e-12);
  // Limits hold.
  p.delay_frames = 1;
  p.max = 2;
  AutoExposure dark(p);
  for (int k = 0; k < 20; ++k) dark.measured(1);
  EXPECT_EQ(dark.exposure(), 2);
}

TEST(CameraEffectsSim, AutoExposureBringsTheRenderedFramesToItsTarget) {
  // A still scene: the loop alone changes the brightness.
  const std::string still =
      "  cam_right: {enabled: false}\n  cam_left: {noise_sigma: 0, "
      "exposure_variation: 0";
  const std::vector<double> free = frame_means(hover_with(5, 0.1, still + "}\n"), "cam_left", 3);
  const double target = std::round(free[0] * 1.6);
  std::ostringstream cams;
  cams << still << ", auto_exposure: {target: " << target
       << ", loop_gain: 0.4, delay_frames: 1}}\n";
  const std::vector<double> m = frame_means(hover_with(5, 0.1, cams.str()), "cam_left", 3);
  ASSERT_EQ(m.size(), 45u);
  std::printf("AE to %.0f (free-running mean %.1f):", target, free[0]);
  int settled = -1;
  for (std::size_t k = 0; k < m.size(); ++k) {
    if (k < 14) std::printf(" %.1f", m[k]);
    const bool in = std::abs(m[k] / target - 1) < 0.05;
    if (!in) settled = -1;
    if (in && settled < 0) settled = static_cast<int>(k);
  }
  std::printf("; within 5 %% from frame %d\n", settled);
  // The closed form from the first frame's ratio (1/1.6): 0.625, 0.625, 0.754, 0.910, 1.019,
  // 1.058, 1.050, 1.027, ... times the target: 5.8 % over at frame 5, within 5 % from frame 7.
  EXPECT_GE(settled, 5);
  EXPECT_LE(settled, 9);
  EXPECT_GT(*std::max_element(m.begin(), m.end()), 1.03 * target) << "the loop overshoots";
  double last = 0;
  for (std::size_t k = 30; k < m.size(); ++k) last += m[k] / 15;
  EXPECT_NEAR(last, target, 0.03 * target);
}

TEST(CameraEffectsSim, SwingsStayWithinTheirAmplitude) {
  const std::string plain = "  cam_right: {enabled: false}\n  cam_left: {noise_sigma: 0}\n";
  const std::vector<double> a = frame_means(survey_with(plain), "cam_left", 4);
  const std::vector<double> b = frame_means(
      survey_with("  cam_right: {enabled: false}\n  cam_left: {noise_sigma: 0, exposure_swing: "
                  "{amplitude: 0.25}}\n"),
      "cam_left", 4);
  ASSERT_EQ(a.size(), b.size());
  double lo = 2, hi = 0, step = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double r = b[k] / a[k];
    lo = std::min(lo, r);
    hi = std::max(hi, r);
    if (k > 0) step = std::max(step, std::abs(r / (b[k - 1] / a[k - 1]) - 1));
  }
  std::printf(
      "swing 0.25 over %zu frames: gain %.3f..%.3f, largest frame-to-frame change %.0f %%\n",
      a.size(), lo, hi, 100 * step);
  EXPECT_GE(lo, 0.75 - 0.01);
  EXPECT_LE(hi, 1.25 + 0.01);
  EXPECT_LT(lo, 0.85);
  EXPECT_GT(hi, 1.15);
}

TEST(CameraEffectsSim, RightCameraDiffersByItsGainEvenUnderSharedAutoExposureAndSwings) {
  const auto ratio_of = [](const Scenario& s) {
    SimulatorOptions o;
    o.duration_s = 2;
    Simulator sim(s, o);
    std::vector<double> left, right;
    while (auto e = sim.next()) {
      if (const auto* f = std::get_if<CameraFrame>(&*e)) {
        (f->camera == "cam_left" ? left : right).push_back(grey_mean(f->image));
      }
    }
    double lo = 10, hi = 0;
    for (std::size_t k = 0; k < left.size(); ++k) {
      lo = std::min(lo, right[k] / left[k]);
      hi = std::max(hi, right[k] / left[k]);
    }
    return std::pair(lo, hi);
  };
  // 1 cm apart at 6 m the two cameras see the same ground.
  const auto same = ratio_of(hover_with(6, 0.01,
                                        "  cam_left: {exposure_variation: 0}\n"
                                        "  cam_right: {exposure_variation: 0}\n"));
  const auto darker = ratio_of(
      hover_with(6, 0.01,
                 "  cam_left: {auto_exposure: {target: 60}, exposure_swing: {amplitude: 0.25}, "
                 "exposure_variation: 0}\n"
                 "  cam_right: {gain: 0.88, exposure_from: cam_left, exposure_variation: 0}\n"));
  std::printf(
      "right/left mean ratio over 30 pairs: gain 1: %.4f..%.4f; gain 0.88 with shared AE "
      "and swings: %.4f..%.4f\n",
      same.first, same.second, darker.first, darker.second);
  EXPECT_NEAR(darker.first, 0.88, 0.0088);
  EXPECT_NEAR(darker.second, 0.88, 0.0088);
}

TEST(CameraEffectsSim, MotionBlurSamplesFollowTheImageMotion) {
  const camera::PinholeCamera cam = camera::pinhole_from_fov(320, 240, geometry::rad(60));
  geometry::Pose a = geometry::Pose::Identity(), b = geometry::Pose::Identity();
  a.translation() = geometry::Vec3(0, 0, -4);
  b.translation() = geometry::Vec3(0.02, 0, -4);  // 2 cm along camera x at 4 m
  EXPECT_NEAR(image_motion_px(cam, a, b), cam.fu * 0.02 / 4, 1e-6);
  // A yaw of 0.01 rad about the optical axis moves the corners by r * 0.01.
  b = a;
  b.rotate(Eigen::AngleAxisd(0.01, geometry::Vec3::UnitZ()));
  EXPECT_NEAR(image_motion_px(cam, a, b), std::hypot(159.5, 119.5) * 0.01, 0.02);
  EXPECT_EQ(motion_blur_samples(0.3), 1);
  EXPECT_EQ(motion_blur_samples(2.5), 5);
  EXPECT_EQ(motion_blur_samples(100), 24);
}

TEST(CameraEffectsSim, TheRealScenariosBlurByTheImageMotionOverTheExposure) {
  // The motion between the start and end of each exposure (taken one frame late, when both
  // instants are in the simulator's past), as the simulator measures it to pick the sub-frames.
  for (const char* name : {"stereo-survey-real", "manual-real"}) {
    const Scenario s = parse(read_scenario(name));
    SimulatorOptions o;
    o.duration_s = 30;
    o.render = false;
    Simulator sim(s, o);
    std::map<std::string, std::vector<double>> blur;
    std::map<std::string, std::int64_t> previous;
    while (auto e = sim.next()) {
      const auto* f = std::get_if<CameraFrame>(&*e);
      if (!f) continue;
      const CameraSpec& c = s.cameras[static_cast<std::size_t>(f->camera_index)];
      if (c.effects.exposure_s > 0 && previous.count(c.name)) {
        const std::int64_t t = previous[c.name];
        const auto half = std::llround(c.effects.exposure_s * 0.5e9);
        const geometry::Pose a = sim.world_T_camera(f->camera_index, t - half);
        const geometry::Pose b = sim.world_T_camera(f->camera_index, t + half);
        blur[c.name].push_back(c.model == CameraModel::omni
                                   ? image_motion_px(c.omni, c.omni_rig.centre_radius_px,
                                                     c.omni_rig.rim_radius_px, a, b)
                                   : image_motion_px(c.pinhole, a, b));
      }
      previous[c.name] = f->stamp_ns;
    }
    for (auto& [camera, v] : blur) {
      std::sort(v.begin(), v.end());
      std::printf(
          "%s %s: motion blur over the exposure: median %.2f px, P95 %.2f px, max %.2f "
          "px\n",
          name, camera.c_str(), v[v.size() / 2], v[v.size() * 95 / 100], v.back());
      if (std::string(name) == "stereo-survey-real") {
        EXPECT_GT(v.back(), 2.0) << camera;
        EXPECT_LT(v.back(), 3.0) << camera;
      }
    }
  }
}

TEST(CameraEffectsSim, NeutralValuesGiveByteIdenticalFrames) {
  std::string text = read_scenario("manual");
  const Scenario plain = parse(text);
  text = text.substr(0, text.find("cameras:"));
  const std::string neutral =
      "gain: 1, offset: 0, exposure_s: 0, shot_noise_gain: 0, vignetting: {model: none}, "
      "exposure_swing: {amplitude: 0}, auto_exposure: {enabled: false}";
  const Scenario same =
      parse(text + "cameras:\n  cam_omni: {rate_hz: 15, " + neutral +
            "}\n  cam_left: {rate_hz: 15, " + neutral + "}\n  cam_right: {rate_hz: 15, " + neutral +
            "}\n  cam_track: {rate_hz: 30, " + neutral + "}\n");
  SimulatorOptions o;
  o.duration_s = 0.2;
  Simulator a(plain, o), b(same, o);
  int frames = 0;
  while (auto ea = a.next()) {
    auto eb = b.next();
    ASSERT_TRUE(eb);
    if (const auto* f = std::get_if<CameraFrame>(&*ea)) {
      ASSERT_EQ(cv::norm(f->image, std::get<CameraFrame>(*eb).image, cv::NORM_INF), 0) << f->camera;
      ++frames;
    }
  }
  EXPECT_EQ(frames, 3 * 3 + 6);
}

TEST(CameraEffectsSim, EffectsAreDeterministicPerSeed) {
  const Scenario s = parse(read_scenario("stereo-survey-real"));
  SimulatorOptions o;
  o.duration_s = 0.3;
  Simulator a(s, o), b(s, o);
  o.seed = 2;
  Simulator c(s, o);
  bool differs = false;
  while (auto ea = a.next()) {
    auto eb = b.next();
    auto ec = c.next();
    if (const auto* f = std::get_if<CameraFrame>(&*ea)) {
      ASSERT_EQ(cv::norm(f->image, std::get<CameraFrame>(*eb).image, cv::NORM_INF), 0);
      differs = differs || cv::norm(f->image, std::get<CameraFrame>(*ec).image, cv::NORM_INF) > 0;
    }
  }
  EXPECT_TRUE(differs);
}

TEST(CameraEffectsSim, TheRealScenariosTurnEveryEffectOn) {
  for (const char* name : {"stereo-survey-real", "manual-real"}) {
    const Scenario s = parse(read_scenario(name));
    for (const CameraSpec& c : s.cameras) {
      if (!c.enabled || (std::string(name) == "stereo-survey-real" && c.name != "cam_left" &&
                         c.name != "cam_right")) {
        continue;
      }
      const CameraEffects& fx = c.effects;
      EXPECT_GT(fx.exposure_s, 0) << name << " " << c.name;
      EXPECT_NE(fx.vignetting.model, render::Vignetting::Model::none) << name << " " << c.name;
      EXPECT_GT(fx.shot_noise_gain, 0) << name << " " << c.name;
      EXPECT_TRUE(fx.auto_exposure.enabled || !fx.exposure_from.empty()) << name << " " << c.name;
    }
  }
  const Scenario sr = parse(read_scenario("stereo-survey-real"));
  EXPECT_EQ(sr.cameras[2].effects.gain, 0.88);
  EXPECT_EQ(sr.cameras[2].effects.exposure_from, "cam_left");
  EXPECT_EQ(sr.cameras[1].effects.swing.amplitude, 0.25);
}

}  // namespace
}  // namespace vireo::sim
