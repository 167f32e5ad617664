// Omni calibration against exact truth: boards rendered through the simulator's own omni camera
// (the paper's mirror, 640x480) at known poses; cv::omnidir recovers xi and K, and the file it
// writes reads back through io's sensor.yaml reader as the simulator's model (the fv sign).
// ctest runs every TEST in its own process, so only two TESTs render the boards (4 s each).
#include <gtest/gtest.h>

#include <cmath>

#include "calibrate/omni.h"
#include "calibrate/sensor.h"
#include "calibrate/synthetic.h"
#include "io/dataset.h"

namespace vireo::calibrate {
namespace {

const Board kBoard{8, 6, 0.04};

struct Fixture {
  camera::OmniCamera truth = camera::paper_omni_camera(640, 480);
  std::vector<View> views;
  std::vector<std::string> missed;
  Fixture() {
    const auto poses = test::omni_poses(kBoard);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const cv::Mat img = test::render_board(truth, kBoard, poses[i], 10 + i);
      const std::string name = "omni_" + std::to_string(i) + ".png";
      auto c = find_board(img, kBoard);
      if (c) {
        views.push_back({name, *c});
      } else {
        missed.push_back(name);
      }
    }
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

OmniCalibration run(bool estimate_distortion) {
  OmniOptions o;
  o.estimate_distortion = estimate_distortion;
  auto r = calibrate_omni(fixture().views, kBoard, {640, 480}, o);
  if (!r) ADD_FAILURE() << r.error();
  return r ? *r : OmniCalibration{};
}

void print(const char* what, const OmniCalibration& c) {
  const camera::OmniCamera& m = c.camera;
  std::printf(
      "%s: xi %.5f fu %.3f fv %.3f cu %.3f cv %.3f  k %.3g %.3g %.3g %.3g  RMS %.4f px "
      "(%zu views)\n",
      what, m.xi, m.fu, m.fv, m.cu, m.cv, m.k1, m.k2, m.p1, m.p2, c.rms_px, c.used.size());
}

double worst_projection_difference(const camera::OmniCamera& t, const camera::OmniCamera& m) {
  double worst = 0;
  for (double theta = 30; theta <= 110; theta += 5) {
    for (double phi = 0; phi < 360; phi += 10) {
      const double th = geometry::rad(theta), ph = geometry::rad(phi);
      const Eigen::Vector3d X(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph),
                              std::cos(th));
      const auto a = t.project(X), b = m.project(X);
      if (!a || !b) return 1e9;
      worst = std::max(worst, (*a - *b).norm());
    }
  }
  return worst;
}

// A camera with every parameter set, for the file tests (no calibration needed).
camera::OmniCamera some_camera() {
  camera::OmniCamera c = camera::paper_omni_camera(640, 480);
  c.xi = 1.0617428290408817;
  c.fu = 163.79502541125336;
  c.fv = -163.74250040007198;
  c.cu = 319.8238985333807;
  c.k1 = 0.03337657378611401;
  c.k2 = 0.0032112439749732292;
  c.p1 = 2.113219948699122e-05;
  c.p2 = -3.393114502482621e-05;
  return c;
}

TEST(OmniCalibration, RecoversTheSimulatorCamera) {
  const Fixture& f = fixture();
  // 15 poses; the two most oblique (100 and 105 degrees from the axis) are too distorted.
  EXPECT_GE(f.views.size(), 12u) << "missed: " << join_names(f.missed);
  const camera::OmniCamera& t = f.truth;
  const OmniCalibration c = run(false);
  const camera::OmniCamera& m = c.camera;
  std::printf("truth: xi %.5f fu %.3f fv %.3f cu %.3f cv %.3f\n", t.xi, t.fu, t.fv, t.cu, t.cv);
  print("found", c);
  // Measured: xi 0.03 %, fu and fv 0.1 %, centre 0.3 px, RMS 0.09 px.
  EXPECT_NEAR(m.xi, t.xi, 0.01 * t.xi);
  EXPECT_NEAR(m.fu, t.fu, 0.005 * std::abs(t.fu));
  EXPECT_NEAR(m.fv, t.fv, 0.005 * std::abs(t.fv));  // fv < 0: mirror-reversed, as the simulator
  EXPECT_NEAR(m.cu, t.cu, 1.0);
  EXPECT_NEAR(m.cv, t.cv, 1.0);
  EXPECT_LT(c.rms_px, 0.2);
  EXPECT_EQ(m.k1, 0);
  EXPECT_EQ(m.p2, 0);
  EXPECT_TRUE(c.rejected.empty()) << join_names(c.rejected);
  EXPECT_EQ(c.used.size(), f.views.size());
  // What the vision loops rely on: the same direction lands on the same pixel (30 to 110 degrees
  // from the mirror axis, all azimuths). Measured: 0.34 px.
  const double worst = worst_projection_difference(t, m);
  std::printf("worst pixel difference to the truth: %.3f px\n", worst);
  EXPECT_LT(worst, 0.5);
}

TEST(OmniCalibration, WithDistortionThePixelsStayWhileXiTradesOffWithK1) {
  const camera::OmniCamera& t = fixture().truth;
  const OmniCalibration c = run(true);  // the tool's default
  print("with distortion", c);
  // xi, the focal lengths and k1 trade off against each other (the unified model is nearly
  // degenerate there over the ring a board covers); the pixels do not. Measured: xi +7 %,
  // fu +3.3 %, k1 0.033, centre 0.3 px, worst pixel 0.41 px. The xi and fu bounds are bounds,
  // not a claim of accuracy.
  EXPECT_NEAR(c.camera.xi, t.xi, 0.10 * t.xi);
  EXPECT_NEAR(c.camera.fu, t.fu, 0.05 * std::abs(t.fu));
  EXPECT_NEAR(c.camera.cu, t.cu, 1.0);
  EXPECT_NEAR(c.camera.cv, t.cv, 1.0);
  EXPECT_LT(c.camera.fv, 0);
  EXPECT_LT(c.rms_px, 0.2);
  const double worst = worst_projection_difference(t, c.camera);
  std::printf("worst pixel difference to the truth: %.3f px\n", worst);
  EXPECT_LT(worst, 1.0);

  // --no-mirror-reversed: OpenCV's signs, the same image in the y-flipped frame.
  OmniOptions o;
  o.mirror_reversed = false;
  auto r = calibrate_omni(fixture().views, kBoard, {640, 480}, o);
  ASSERT_TRUE(r.ok()) << r.error();
  const camera::OmniCamera& m = c.camera;
  EXPECT_NE(m.p1, 0);
  EXPECT_GT(r->camera.fv, 0);
  EXPECT_EQ(r->camera.fv, -m.fv);
  EXPECT_EQ(r->camera.p1, -m.p1);
  EXPECT_EQ(r->camera.fu, m.fu);
  EXPECT_EQ(r->camera.xi, m.xi);
  EXPECT_EQ(r->camera.p2, m.p2);
  for (const Eigen::Vector3d& X : {Eigen::Vector3d(0.3, -0.5, 0.4), Eigen::Vector3d(-1, 0.2, 0)}) {
    const auto a = m.project(X), b = r->camera.project({X.x(), -X.y(), X.z()});
    ASSERT_TRUE(a && b);
    EXPECT_LT((*a - *b).norm(), 1e-9);
  }
}

TEST(OmniCalibration, SensorYamlReadsBackAsTheSameModel) {
  const camera::OmniCamera m = some_camera();
  SensorExtras extras;
  extras.rate_hz = 15;
  extras.body_T_sensor.translate(geometry::Vec3(0, 0, 0.3));
  const std::string text = sensor_yaml_text(omni_camera_info(m, extras));
  auto parsed = io::parse_sensor_yaml(text, "sensor.yaml");
  ASSERT_TRUE(parsed.ok()) << parsed.error() << "\n" << text;
  const sensor::CameraInfo& info = parsed->camera;
  EXPECT_EQ(info.model, sensor::CameraInfo::Model::omni);
  EXPECT_EQ(info.rate_hz, 15);
  EXPECT_TRUE(info.body_T_sensor.isApprox(extras.body_T_sensor, 1e-15));
  const camera::OmniCamera r = info.omni();
  EXPECT_EQ(r.width, 640);
  EXPECT_EQ(r.height, 480);
  // Shortest round-trip numbers: bit-identical.
  EXPECT_EQ(r.xi, m.xi);
  EXPECT_EQ(r.fu, m.fu);
  EXPECT_EQ(r.fv, m.fv);
  EXPECT_EQ(r.cu, m.cu);
  EXPECT_EQ(r.cv, m.cv);
  EXPECT_EQ(r.k1, m.k1);
  EXPECT_EQ(r.k2, m.k2);
  EXPECT_EQ(r.p1, m.p1);
  EXPECT_EQ(r.p2, m.p2);
}

TEST(OmniCalibration, WithoutRateTheFileSaysNothingAndTheReaderAsks) {
  const std::string text = sensor_yaml_text(omni_camera_info(some_camera(), {}));
  EXPECT_EQ(text.find("rate_hz"), std::string::npos);
  EXPECT_NE(text.find("camera_model: omni"), std::string::npos);
  auto parsed = io::parse_sensor_yaml(text, "sensor.yaml");
  ASSERT_FALSE(parsed.ok());
  EXPECT_NE(parsed.error().find("rate_hz"), std::string::npos) << parsed.error();
}

TEST(OmniCalibration, ABlankImageIsRejected) {
  auto c = find_board(test::blank_image(640, 480), kBoard);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error(), "board 8x6 not found");
}

TEST(OmniCalibration, TooFewViewsIsAnErrorThatNamesThem) {
  const std::vector<cv::Point2d> corners(kBoard.corners(), cv::Point2d(1, 2));
  const std::vector<View> three = {{"a.png", corners}, {"b.png", corners}, {"c.png", corners}};
  auto r = calibrate_omni(three, kBoard, {640, 480});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), "omni: 3 views with the board (a.png, b.png, c.png), need at least 4");
  auto none = calibrate_omni({}, kBoard, {640, 480});
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error(), "omni: 0 views with the board, need at least 4");
}

}  // namespace
}  // namespace vireo::calibrate
