// Scenario files: the shipped ones parse and say what they should; bad ones fail with the file,
// line and field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/scenario.h"
#include "sim/source.h"

namespace vireo::sim {
namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Scenario load(const std::string& name) {
  const auto path = std::filesystem::path(VIREO_SCENARIO_DIR) / (name + ".yaml");
  auto r = parse_scenario(read(path), path.filename().string());
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error());
  return r.ok() ? *r : Scenario{};
}

TEST(Scenario, EveryShippedFileParsesAndIsNamedAfterItsFile) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(VIREO_SCENARIO_DIR)) {
    if (e.path().extension() != ".yaml") continue;
    auto r = parse_scenario(read(e.path()), e.path().filename().string());
    ASSERT_TRUE(r.ok()) << r.error();
    EXPECT_EQ(r->name, e.path().stem().string());
    EXPECT_FALSE(r->description.empty());
    ++n;
  }
  EXPECT_GE(n, 5);
}

TEST(Scenario, TheRequiredScenariosSayWhatTheyAreFor) {
  const Scenario manual = load("manual");
  EXPECT_EQ(manual.pilot, PilotMode::manual);
  EXPECT_NEAR(geometry::deg(manual.manual.roll_amplitude_rad), 25, 1e-12);
  EXPECT_NEAR(geometry::deg(manual.manual.pitch_amplitude_rad), 15, 1e-12);
  ASSERT_EQ(manual.targets.size(), 1u);
  EXPECT_EQ(manual.targets[0].kind, TargetKind::ground_mark);

  const Scenario wp = load("waypoints");
  EXPECT_EQ(wp.pilot, PilotMode::waypoints);
  EXPECT_EQ(wp.waypoints.waypoints.size(), 4u);
  EXPECT_TRUE(wp.waypoints.loop);

  const Scenario hover = load("hover-static-target");
  EXPECT_EQ(hover.pilot, PilotMode::hover);
  EXPECT_EQ(hover.targets.at(0).kind, TargetKind::ground_mark);

  const Scenario van = load("track-van");
  EXPECT_EQ(van.targets.at(0).kind, TargetKind::van);
  EXPECT_EQ(van.targets.at(0).path_m.size(), 4u);
  EXPECT_DOUBLE_EQ(van.duration_s, 180);

  const Scenario survey = load("stereo-survey");
  EXPECT_EQ(survey.pilot, PilotMode::waypoints);
  EXPECT_DOUBLE_EQ(survey.duration_s, 60);
  for (const auto& w : survey.waypoints.waypoints) {
    EXPECT_GE(-w.world_p_m.z(), 1.0);
    EXPECT_LE(-w.world_p_m.z(), 10.0);
  }
  EXPECT_DOUBLE_EQ(survey.rig.stereo_baseline_m, 0.10);
}

TEST(Scenario, DefaultsGiveTheDocumentedRig) {
  auto r = parse_scenario("name: x\n", "x.yaml");
  ASSERT_TRUE(r.ok()) << r.error();
  const auto& cams = r->cameras;
  ASSERT_EQ(cams.size(), 4u);
  EXPECT_EQ(cams[0].name, "cam_omni");
  EXPECT_EQ(cams[0].model, CameraModel::omni);
  EXPECT_EQ(cams[0].width(), 640);
  EXPECT_EQ(cams[0].height(), 480);
  EXPECT_EQ(cams[1].name, "cam_left");
  EXPECT_EQ(cams[1].width(), 320);
  EXPECT_EQ(cams[1].height(), 240);
  EXPECT_DOUBLE_EQ(cams[1].rate_hz, 15);
  EXPECT_EQ(cams[2].name, "cam_right");
  const double baseline =
      (cams[2].body_T_sensor.translation() - cams[1].body_T_sensor.translation()).norm();
  EXPECT_NEAR(baseline, 0.10, 1e-12);
  // The right camera is along +x of the left camera's frame (rectified pair, x right).
  const Eigen::Vector3d right_in_left =
      cams[1].body_T_sensor.inverse() * cams[2].body_T_sensor.translation();
  EXPECT_TRUE(right_in_left.isApprox(Eigen::Vector3d(0.10, 0, 0), 1e-12));
  EXPECT_EQ(cams[3].name, "cam_track");
  EXPECT_EQ(cams[3].width(), 640);
  EXPECT_DOUBLE_EQ(cams[3].rate_hz, 30);
  EXPECT_TRUE(cams[3].on_pantilt);
}

TEST(Scenario, CameraSectionChangesRatesBaselineAndResolution) {
  auto r = parse_scenario(
      "cameras:\n"
      "  stereo_baseline_m: 0.2\n"
      "  cam_omni: {rate_hz: 30, mirror: {kind: parabolic, four_p_mm: 20, focal_px: 8000}}\n"
      "  cam_left: {resolution: [640, 480]}\n"
      "  cam_track: {enabled: false}\n",
      "c.yaml");
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_DOUBLE_EQ(r->cameras[0].rate_hz, 30);
  EXPECT_DOUBLE_EQ(r->cameras[0].omni.xi, 1.0);
  EXPECT_EQ(r->cameras[1].pinhole.width, 640);
  EXPECT_NEAR(r->cameras[1].pinhole.cu, 319.5, 1e-12);
  EXPECT_NEAR(
      (r->cameras[2].body_T_sensor.translation() - r->cameras[1].body_T_sensor.translation())
          .norm(),
      0.2, 1e-12);
  EXPECT_FALSE(r->cameras[3].enabled);
  EXPECT_FALSE(r->cameras[0].omni_opencv_convention);
}

TEST(Scenario, OmniConventionOpencvKeepsTheRenderedCamera) {
  // Only the description changes (sim::camera_info writes fv > 0); the renderer's model does not.
  auto r = parse_scenario("cameras:\n  cam_omni: {convention: opencv}\n", "c.yaml");
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_TRUE(r->cameras[0].omni_opencv_convention);
  EXPECT_LT(r->cameras[0].omni.fv, 0);
}

struct Bad {
  const char* text;
  const char* error;
};

class ScenarioErrors : public ::testing::TestWithParam<Bad> {};

TEST_P(ScenarioErrors, NameTheFileLineAndField) {
  auto r = parse_scenario(GetParam().text, "t.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), GetParam().error);
}

INSTANTIATE_TEST_SUITE_P(
    Scenario, ScenarioErrors,
    ::testing::Values(
        Bad{"name: t\npilot:\n  mode: fly\n",
            "t.yaml:3: field 'pilot.mode': expected one of manual, waypoints, hover, got 'fly'"},
        Bad{"world:\n  clod_cover: 0.3\n", "t.yaml:2: field 'world.clod_cover': unknown field"},
        Bad{"wind:\n  gust_sigma_mps: strong\n",
            "t.yaml:2: field 'wind.gust_sigma_mps': expected a number, got 'strong'"},
        Bad{"vehicle:\n  position_ned_m: [0, 0]\n",
            "t.yaml:2: field 'vehicle.position_ned_m': expected 3 numbers, got 2"},
        Bad{"world:\n  cloud_cover: 1.5\n",
            "t.yaml:2: field 'world.cloud_cover': must be within 0..1, got 1.5"},
        Bad{"vehicle:\n  position_ned_m: [0, 0, 3]\n",
            "t.yaml:2: field 'vehicle.position_ned_m': the vehicle must start at least 0.5 m "
            "above the ground (down < -0.5)"},
        Bad{"pilot:\n  mode: waypoints\n", "t.yaml:2: field 'pilot.waypoints': missing"},
        Bad{"pilot:\n  mode: hover\n  roll_amplitude_deg: 20\n",
            "t.yaml:3: field 'pilot.roll_amplitude_deg': not used in mode 'hover'"},
        Bad{"pilot:\n  mode: waypoints\n  waypoints:\n    - {position_ned_m: [1, 2, -5], sped_mps: "
            "2}\n",
            "t.yaml:4: field 'pilot.waypoints[0].sped_mps': unknown field"},
        Bad{"targets:\n  - kind: tank\n",
            "t.yaml:2: field 'targets[0].kind': expected ground_mark or van, got 'tank'"},
        Bad{"targets:\n  - kind: van\n    path_ned_m: [[0, 0]]\n",
            "t.yaml:3: field 'targets[0].path_ned_m': expected a list of at least 2 points [north, "
            "east]"},
        Bad{"targets:\n  - kind: ground_mark\n    position_ned_m: [3, 4, -2]\n",
            "t.yaml:3: field 'targets[0].position_ned_m': targets stand on the ground: down must "
            "be 0"},
        Bad{"cameras:\n  cam_left: {resolution: [320.5, 240]}\n",
            "t.yaml:2: field 'cameras.cam_left.resolution': expected [width, height], integers in "
            "16..4096"},
        Bad{"cameras:\n  cam_omni: {mirror: {kind: conical}}\n",
            "t.yaml:2: field 'cameras.cam_omni.mirror.kind': expected parabolic, hyperbolic, "
            "elliptical or planar, got 'conical'"},
        Bad{"cameras:\n  cam_omni: {convention: kalibr}\n",
            "t.yaml:2: field 'cameras.cam_omni.convention': expected vireo or opencv, got "
            "'kalibr'"},
        Bad{"seed: -4\n", "t.yaml:1: field 'seed': must be >= 0"},
        // Camera effects (docs/simulator.md, "Camera effects").
        Bad{"cameras:\n  cam_right: {gain: 20}\n",
            "t.yaml:2: field 'cameras.cam_right.gain': must be within 0.1..10, got 20"},
        Bad{"cameras:\n  cam_left:\n    exposure_swing: {amplitude: 0.7}\n",
            "t.yaml:3: field 'cameras.cam_left.exposure_swing.amplitude': must be within 0..0.5, "
            "got 0.7"},
        Bad{"cameras:\n  cam_left:\n    exposure_s: 0.5\n",
            "t.yaml:3: field 'cameras.cam_left.exposure_s': must be within 0..0.1, got 0.5"},
        Bad{"cameras:\n  cam_left:\n    auto_exposure: {target: 300}\n",
            "t.yaml:3: field 'cameras.cam_left.auto_exposure.target': must be within 10..245, "
            "got 300"},
        Bad{"cameras:\n  cam_left:\n    auto_exposure: {target: 100, gian: 0.5}\n",
            "t.yaml:3: field 'cameras.cam_left.auto_exposure.gian': unknown field"},
        Bad{"cameras:\n  cam_left:\n    jpeg_quality: 0\n",
            "t.yaml:3: field 'cameras.cam_left.jpeg_quality': must be within 1..100, got 0"},
        Bad{"cameras:\n  cam_left:\n    shot_noise_gain: -1\n",
            "t.yaml:3: field 'cameras.cam_left.shot_noise_gain': must be within 0..4, got -1"},
        Bad{"cameras:\n  cam_left:\n    vignetting: {model: cos2}\n",
            "t.yaml:3: field 'cameras.cam_left.vignetting.model': expected none, cos4 or "
            "polynomial, got 'cos2'"},
        Bad{"cameras:\n  cam_omni:\n    vignetting: {model: cos4}\n",
            "t.yaml:3: field 'cameras.cam_omni.vignetting.model': cos4 needs a pinhole camera "
            "(the lens angle of a mirror pixel is not its ray's); use polynomial"},
        Bad{"cameras:\n  cam_left:\n    vignetting: {model: polynomial, k2: -0.9, k4: -0.2}\n",
            "t.yaml:3: field 'cameras.cam_left.vignetting.k4': the gain at the corner, 1 + k2 + "
            "k4 = -0.1, must be within 0.05..2"},
        Bad{"cameras:\n  cam_left:\n    exposure_from: cam_right\n",
            "t.yaml:3: field 'cameras.cam_left.exposure_from': expected a camera before this one "
            "in the rig, got 'cam_right'"},
        Bad{"cameras:\n  cam_right:\n    exposure_from: cam_left\n    exposure_swing: "
            "{amplitude: 0.1}\n",
            "t.yaml:3: field 'cameras.cam_right.exposure_from': a camera that takes its exposure "
            "from 'cam_left' has no auto_exposure or exposure_swing of its own"},
        Bad{"- just\n- a list\n", "t.yaml:1: expected a mapping, got a list"}));

TEST(Scenario, SyntaxErrorsNameTheLine) {
  auto r = parse_scenario("name: t\nworld: [1, 2\n", "t.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().rfind("t.yaml:3: not valid YAML: ", 0), 0u) << r.error();
}

}  // namespace
}  // namespace vireo::sim
