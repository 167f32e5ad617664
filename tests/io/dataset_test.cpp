// The ASL/EuRoC dataset writer and reader: exact round trips, datasets from other tools, and
// malformed files rejected with the file, line and field.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <random>

#include "io/dataset.h"
#include "io/test_support.h"

namespace vireo::io {

using sensor::Event;
using sensor::Frame;

using sensor::CameraInfo;
using sensor::GpsSample;
using sensor::OnboardSample;
using sensor::PanTiltMount;
using sensor::PanTiltSample;
using sensor::StateSample;
using sensor::TruthSample;
namespace {

using test::read_file;
using test::TempDir;
using test::write_file;

TEST(FormatDouble, ReadsBackToTheSameDouble) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  for (int i = 0; i < 100000; ++i) {
    const double v = i % 3 == 0 ? u(rng) : i % 3 == 1 ? u(rng) * 1e-9 : std::ldexp(u(rng), 40);
    const std::string s = format_double(v);
    EXPECT_EQ(std::stod(s), v) << s;
  }
  EXPECT_EQ(format_double(0.5), "0.5");
  EXPECT_EQ(format_double(15), "15");
}

CameraInfo omni_camera() {
  CameraInfo c;
  c.name = "cam_omni";
  c.model = CameraInfo::Model::omni;
  c.width = 64;
  c.height = 48;
  c.rate_hz = 15;
  c.body_T_sensor.translate(geometry::Vec3(0, 0, 0.3));
  c.intrinsics = {0.9952, 15.86, -15.86, 31.5, 23.5};
  c.distortion_coefficients = {0.01, -0.002, 1e-4, -2e-4};
  c.comment = "omni for the test";
  c.mask = cv::Mat(48, 64, CV_8UC1, cv::Scalar(255));
  cv::circle(c.mask, {32, 24}, 5, cv::Scalar(0), -1);
  return c;
}

CameraInfo pinhole_camera(const std::string& name) {
  CameraInfo c;
  c.name = name;
  c.width = 32;
  c.height = 24;
  c.rate_hz = 30;
  c.body_T_sensor = geometry::Pose::Identity();
  c.body_T_sensor.translate(geometry::Vec3(0.05, -0.05, 0.2));
  c.body_T_sensor.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  c.intrinsics = {27.7128, 27.7128, 15.5, 11.5};
  return c;
}

CameraInfo track_camera() {
  CameraInfo c = pinhole_camera("cam_track");
  PanTiltMount m;
  m.body_T_platform.translate(geometry::Vec3(0.15, 0, 0.25));
  m.platform_T_camera.translate(geometry::Vec3(0.04, 0, 0));
  m.pan_min_rad = -1.5;
  m.pan_max_rad = 1.5;
  m.tilt_min_rad = -0.5;
  m.tilt_max_rad = 1.5;
  c.pantilt = m;
  return c;
}

void expect_same_camera(const CameraInfo& a, const CameraInfo& b) {
  EXPECT_EQ(a.model, b.model);
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.rate_hz, b.rate_hz);
  EXPECT_EQ(a.body_T_sensor.matrix(), b.body_T_sensor.matrix());
  EXPECT_EQ(a.intrinsics, b.intrinsics);
  EXPECT_EQ(a.distortion_model, b.distortion_model);
  EXPECT_EQ(a.distortion_coefficients, b.distortion_coefficients);
  EXPECT_EQ(a.pantilt.has_value(), b.pantilt.has_value());
  if (a.pantilt && b.pantilt) {
    EXPECT_EQ(a.pantilt->body_T_platform.matrix(), b.pantilt->body_T_platform.matrix());
    EXPECT_EQ(a.pantilt->platform_T_camera.matrix(), b.pantilt->platform_T_camera.matrix());
    EXPECT_EQ(a.pantilt->pan_max_rad, b.pantilt->pan_max_rad);
    EXPECT_EQ(a.pantilt->tilt_min_rad, b.pantilt->tilt_min_rad);
  }
}

TEST(SensorYaml, RoundTripsEveryField) {
  for (const CameraInfo& c : {omni_camera(), pinhole_camera("cam_left"), track_camera()}) {
    const std::string text = sensor_yaml(c);
    auto parsed = parse_sensor_yaml(text, "sensor.yaml");
    ASSERT_TRUE(parsed.ok()) << parsed.error() << "\n" << text;
    expect_same_camera(c, parsed->camera);
    EXPECT_EQ(parsed->mask_file, c.mask.empty() ? "" : "mask.png");
  }
}

TEST(SensorYaml, LooksLikeKalibrAndEuRoC) {
  const std::string text = sensor_yaml(omni_camera());
  EXPECT_NE(text.find("sensor_type: camera"), std::string::npos) << text;
  EXPECT_NE(text.find("T_BS:\n  cols: 4\n  rows: 4\n  data: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.3, "
                      "0, 0, 0, 1]"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("rate_hz: 15"), std::string::npos);
  EXPECT_NE(text.find("resolution: [64, 48]"), std::string::npos);
  EXPECT_NE(text.find("camera_model: omni"), std::string::npos);
  EXPECT_NE(text.find("intrinsics: [0.9952, 15.86, -15.86, 31.5, 23.5]"), std::string::npos);
  EXPECT_NE(text.find("distortion_model: radial-tangential"), std::string::npos);
  EXPECT_NE(text.find("mask: mask.png"), std::string::npos);
}

Frame frame(const std::string& cam, int index, std::int64_t t, int w, int h, int seed) {
  Frame f;
  f.camera = cam;
  f.camera_index = index;
  f.stamp_ns = t;
  f.image = cv::Mat(h, w, CV_8UC3);
  cv::randu(f.image, cv::Scalar::all(0), cv::Scalar::all(256));
  f.image.at<cv::Vec3b>(0, 0) = cv::Vec3b(seed, 0, 0);
  return f;
}

template <class T>
T state(std::int64_t t, double k) {
  T s;
  s.stamp_ns = t;
  s.world_p_m = {k * 0.1, -k / 3, -20 + std::sin(k)};
  s.world_q_body =
      geometry::Quat(Eigen::AngleAxisd(k * 0.01, Eigen::Vector3d(1, 2, 3).normalized()));
  s.world_v_mps = {std::cos(k), 1 / (k + 1), 0.3};
  s.gyro_bias_radps = {1e-3 * k, -2e-4, 3e-5};
  s.accel_bias_mps2 = {0.01, -0.02 * k, 0.03};
  return s;
}

bool same(const Event& a, const Event& b) {
  if (a.index() != b.index()) return false;
  if (const auto* f = std::get_if<Frame>(&a)) {
    const auto& g = std::get<Frame>(b);
    return f->camera == g.camera && f->stamp_ns == g.stamp_ns && f->image.size == g.image.size &&
           f->image.type() == g.image.type() && cv::norm(f->image, g.image, cv::NORM_INF) == 0;
  }
  const auto same_state = [](const StateSample& x, const StateSample& y) {
    return x.stamp_ns == y.stamp_ns && x.world_p_m == y.world_p_m &&
           x.world_q_body.coeffs() == y.world_q_body.coeffs() && x.world_v_mps == y.world_v_mps &&
           x.gyro_bias_radps == y.gyro_bias_radps && x.accel_bias_mps2 == y.accel_bias_mps2;
  };
  if (const auto* s = std::get_if<TruthSample>(&a)) return same_state(*s, std::get<TruthSample>(b));
  if (const auto* s = std::get_if<OnboardSample>(&a))
    return same_state(*s, std::get<OnboardSample>(b));
  if (const auto* p = std::get_if<PanTiltSample>(&a)) {
    const auto& q = std::get<PanTiltSample>(b);
    return p->stamp_ns == q.stamp_ns && p->pan_rad == q.pan_rad && p->tilt_rad == q.tilt_rad &&
           p->pan_cmd == q.pan_cmd && p->tilt_cmd == q.tilt_cmd;
  }
  const auto& g = std::get<GpsSample>(a);
  const auto& h = std::get<GpsSample>(b);
  return g.stamp_ns == h.stamp_ns && g.world_p_m == h.world_p_m && g.world_v_mps == h.world_v_mps;
}

TEST(Dataset, WriteThenReadGivesTheSameEventsBitForBit) {
  TempDir dir("roundtrip");
  const std::vector<CameraInfo> cams = {omni_camera(), pinhole_camera("cam_left"), track_camera()};
  auto w = DatasetWriter::create(dir.path(), cams);
  ASSERT_TRUE(w.ok()) << w.error();
  std::vector<Event> events;
  for (int k = 0; k < 60; ++k) {
    const std::int64_t t = k * 5'000'000;
    events.push_back(state<TruthSample>(t, k));
    if (k % 2 == 0) events.push_back(state<OnboardSample>(t, k + 0.5));
    if (k % 20 == 0) events.push_back(GpsSample{t, {k * 1.0, 2.0, -20.1}, {0.1, 0.2, -0.01 * k}});
    if (k % 4 == 0) events.push_back(PanTiltSample{t, 0.001 * k, 0.785 + 1e-4 * k, 127.5, 159.375});
    if (k % 13 == 0) events.push_back(frame("cam_omni", 0, t, 64, 48, k));
    if (k % 13 == 0) events.push_back(frame("cam_left", 1, t, 32, 24, k));
    if (k % 7 == 0) events.push_back(frame("cam_track", 2, t, 32, 24, k));
  }
  for (const Event& e : events) ASSERT_FALSE((*w)->write(e)) << "write";
  ASSERT_FALSE((*w)->close());

  auto r = DatasetReader::open(dir.path());
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r->cameras().size(), 3u);
  EXPECT_EQ(r->cameras()[0].name, "cam_omni");
  EXPECT_EQ(r->cameras()[1].name, "cam_left");
  EXPECT_EQ(r->cameras()[2].name, "cam_track");
  for (std::size_t i = 0; i < cams.size(); ++i) expect_same_camera(cams[i], r->cameras()[i]);
  EXPECT_EQ(cv::norm(r->cameras()[0].mask, cams[0].mask, cv::NORM_INF), 0);
  std::size_t n = 0;
  while (auto e = r->next()) {
    ASSERT_LT(n, events.size());
    EXPECT_TRUE(same(*e, events[n])) << "event " << n;
    ++n;
  }
  EXPECT_TRUE(r->error().empty()) << r->error();
  EXPECT_EQ(n, events.size());
  EXPECT_EQ(r->span_ns(), std::make_pair(std::int64_t{0}, std::int64_t{59 * 5'000'000}));

  // The files look like EuRoC's.
  const std::string truth = read_file(dir.path() / "mav0/state_groundtruth_estimate0/data.csv");
  EXPECT_EQ(truth.substr(0, truth.find('\n')), kStateCsvHeader);
  const std::string cam = read_file(dir.path() / "mav0/cam_left/data.csv");
  EXPECT_EQ(cam.substr(0, cam.find('\n') + 1), "#timestamp [ns],filename\n");
  EXPECT_NE(cam.find("\n0,0.png\n65000000,65000000.png\n"), std::string::npos) << cam;
  EXPECT_TRUE(fs::exists(dir.path() / "mav0/cam_omni/mask.png"));
  EXPECT_TRUE(fs::exists(dir.path() / "mav0/cam_track/data/0.png"));
}

TEST(Dataset, RefusesToOverwriteARecording) {
  TempDir dir("overwrite");
  ASSERT_TRUE(DatasetWriter::create(dir.path(), {pinhole_camera("cam_left")}).ok());
  auto again = DatasetWriter::create(dir.path(), {pinhole_camera("cam_left")});
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.error(),
            (dir.path() / "mav0").string() + " already exists: record into a new directory");
}

// A dataset as another tool (EuRoC's own layout) writes it: cam0 with EuRoC's sensor.yaml, an imu0
// stream Vireo does not read, CRLF line ends, grey images, no onboard state, no pan-tilt.
TEST(Dataset, ReadsEuRoCStyleDatasetsFromOtherTools) {
  TempDir dir("euroc");
  const fs::path m = dir.path() / "mav0";
  write_file(m / "cam0/sensor.yaml",
             "%YAML:1.0\n"
             "# General sensor definitions.\n"
             "sensor_type: camera\n"
             "comment: VI-Sensor cam0 (MT9M034)\n"
             "\n"
             "# Sensor extrinsics wrt. the body-frame.\n"
             "T_BS:\n"
             "  cols: 4\n"
             "  rows: 4\n"
             "  data: [0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975,\n"
             "         0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768,\n"
             "        -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949,\n"
             "         0.0, 0.0, 0.0, 1.0]\n"
             "\n"
             "# Camera specific definitions.\n"
             "rate_hz: 20\n"
             "resolution: [752, 480]\n"
             "camera_model: pinhole\n"
             "intrinsics: [458.654, 457.296, 367.215, 248.375] #fu, fv, cu, cv\n"
             "distortion_model: radial-tangential\n"
             "distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n");
  write_file(m / "cam0/data.csv",
             "#timestamp [ns],filename\r\n1403636579763555584,1403636579763555584.png\r\n"
             "1403636579813555456,1403636579813555456.png\r\n");
  fs::create_directories(m / "cam0/data");
  const cv::Mat grey(480, 752, CV_8UC1, cv::Scalar(90));
  cv::imwrite((m / "cam0/data/1403636579763555584.png").string(), grey);
  cv::imwrite((m / "cam0/data/1403636579813555456.png").string(), grey);
  write_file(m / "imu0/sensor.yaml", "sensor_type: imu\ncomment: VI-Sensor IMU (ADIS16448)\n");
  write_file(m / "imu0/data.csv",
             "#timestamp [ns],w_RS_S_x [rad s^-1]\n1403636579758555392,-0.09\n");
  write_file(
      m / "state_groundtruth_estimate0/data.csv",
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
      "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
      "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], "
      "b_a_RS_S_z [m s^-2]\r\n"
      "1403636580838555648,4.688319,-1.786938,0.783338,0.534108,-0.153029,-0.827383,-0.082152,"
      "-0.027876,0.033207,0.800006,-0.003172,0.021267,0.078502,-0.025266,0.136696,0.075593\r\n");
  auto r = DatasetReader::open(dir.path());
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r->cameras().size(), 1u);
  EXPECT_EQ(r->cameras()[0].name, "cam0");
  EXPECT_DOUBLE_EQ(r->cameras()[0].intrinsics[0], 458.654);
  EXPECT_DOUBLE_EQ(r->cameras()[0].distortion_coefficients[3], 1.76187114e-05);
  EXPECT_EQ(r->truth().size(), 1u);
  EXPECT_DOUBLE_EQ(r->truth()[0].world_q_body.w(), 0.534108);
  EXPECT_DOUBLE_EQ(r->truth()[0].accel_bias_mps2.z(), 0.075593);
  EXPECT_TRUE(r->onboard().empty());
  EXPECT_TRUE(r->pantilt().empty());
  int frames = 0;
  while (auto e = r->next()) {
    if (const auto* f = std::get_if<Frame>(&*e)) {
      EXPECT_EQ(f->image.type(), CV_8UC1);
      ++frames;
    }
  }
  EXPECT_EQ(frames, 2);
  EXPECT_TRUE(r->error().empty());
}

// --- malformed files -----------------------------------------------------------------------------

const char* const kSensorYaml =
    "sensor_type: camera\n"                                                 // 1
    "comment: test camera\n"                                                // 2
    "T_BS:\n"                                                               // 3
    "  cols: 4\n"                                                           // 4
    "  rows: 4\n"                                                           // 5
    "  data: [0, -1, 0, 0.05, 1, 0, 0, -0.05, 0, 0, 1, 0.2, 0, 0, 0, 1]\n"  // 6
    "rate_hz: 15\n"                                                         // 7
    "resolution: [32, 24]\n"                                                // 8
    "camera_model: pinhole\n"                                               // 9
    "intrinsics: [30, 30, 15.5, 11.5]\n"                                    // 10
    "distortion_model: radial-tangential\n"                                 // 11
    "distortion_coefficients: [0, 0, 0, 0]\n";                              // 12

std::string replace_line(const std::string& text, int line, const std::string& with) {
  std::istringstream in(text);
  std::string l, out;
  for (int i = 1; std::getline(in, l); ++i) {
    if (i == line) {
      if (!with.empty()) out += with + "\n";
    } else {
      out += l + "\n";
    }
  }
  return out;
}

void make_valid(const fs::path& dir) {
  const fs::path cam = dir / "mav0/cam_left";
  fs::create_directories(cam / "data");
  write_file(cam / "sensor.yaml", kSensorYaml);
  write_file(cam / "data.csv", "#timestamp [ns],filename\n100,100.png\n200,200.png\n");
  const cv::Mat img(24, 32, CV_8UC3, cv::Scalar(1, 2, 3));
  cv::imwrite((cam / "data/100.png").string(), img);
  cv::imwrite((cam / "data/200.png").string(), img);
  write_file(dir / "mav0/state_groundtruth_estimate0/data.csv",
             std::string(kStateCsvHeader) + "\n100,0,0,-5,1,0,0,0\n200,0,0,-5,1,0,0,0\n");
}

struct BadFile {
  const char* name;
  const char* file;     // relative to the dataset dir; "" = none
  std::string content;  // new content; "<delete>" removes the file
  std::string error;    // expected message after "DIR/"
};

std::vector<BadFile> bad_files() {
  const std::string cam_csv = "mav0/cam_left/data.csv";
  const std::string yaml = "mav0/cam_left/sensor.yaml";
  const std::string truth = "mav0/state_groundtruth_estimate0/data.csv";
  const std::string hdr = "#timestamp [ns],filename\n";
  const std::string shdr = std::string(kStateCsvHeader) + "\n";
  const std::string masked = std::string(kSensorYaml) + "mask: mask.png\n";
  return {
      {"BadTimestamp", "mav0/cam_left/data.csv", hdr + "100,100.png\n12x,200.png\n",
       cam_csv + ":3: field 'timestamp': '12x' is not an integer"},
      {"MissingFilename", "mav0/cam_left/data.csv", hdr + "100,100.png\n200\n",
       cam_csv + ":3: field 'filename': missing (row has 1 columns, expected 2)"},
      {"ExtraColumn", "mav0/cam_left/data.csv", hdr + "100,100.png,x\n",
       cam_csv + ":2: row has 3 columns, expected 2"},
      {"ImageMissing", "mav0/cam_left/data.csv", hdr + "100,100.png\n300,300.png\n",
       cam_csv + ":3: field 'filename': data/300.png does not exist"},
      // Timestamps are integers of ns: nan, inf, exponents and int64 overflow are refused.
      {"StampNaN", "mav0/cam_left/data.csv", hdr + "100,100.png\nnan,200.png\n",
       cam_csv + ":3: field 'timestamp': 'nan' is not an integer"},
      {"StampExponent", "mav0/cam_left/data.csv", hdr + "100,100.png\n2e2,200.png\n",
       cam_csv + ":3: field 'timestamp': '2e2' is not an integer"},
      {"StampOverflow", "mav0/cam_left/data.csv",
       hdr + "100,100.png\n9223372036854775808,200.png\n",
       cam_csv + ":3: field 'timestamp': '9223372036854775808' is outside 0..9223372036854775807"},
      {"StateStampInf", "mav0/state_groundtruth_estimate0/data.csv",
       shdr + "100,0,0,-5,1,0,0,0\ninf,0,0,-5,1,0,0,0\n",
       truth + ":3: field 'timestamp': 'inf' is not an integer"},
      {"StateStampFraction", "mav0/state_groundtruth_estimate0/data.csv",
       shdr + "100.5,0,0,-5,1,0,0,0\n", truth + ":2: field 'timestamp': '100.5' is not an integer"},
      {"OnboardStampHuge", "mav0/state_onboard0/data.csv", shdr + "1e30,0,0,-5,1,0,0,0\n",
       "mav0/state_onboard0/data.csv:2: field 'timestamp': '1e30' is not an integer"},
      // File names stay inside data/ (each of these names a file that exists).
      {"FilenameClimbsOut", "mav0/cam_left/data.csv", hdr + "100,100.png\n200,../data/200.png\n",
       cam_csv + ":3: field 'filename': ../data/200.png climbs out of data/ (..)"},
      {"FilenameClimbsOutDeep", "mav0/cam_left/data.csv",
       hdr + "100,100.png\n200,../../cam_left/data/200.png\n",
       cam_csv + ":3: field 'filename': ../../cam_left/data/200.png climbs out of data/ (..)"},
      {"FilenameNul", "mav0/cam_left/data.csv",
       hdr + "100,100.png\n200,200.png" + std::string(1, '\0') + ".bak\n",
       cam_csv + ":3: field 'filename': 200.png\\x00.bak has a control character"},
      {"FilenameBackslash", "mav0/cam_left/data.csv", hdr + "100,100.png\n200,..\\200.png\n",
       cam_csv + ":3: field 'filename': ..\\200.png has a backslash (the separator is /)"},
      {"StampNotIncreasing", "mav0/cam_left/data.csv", hdr + "100,100.png\n100,200.png\n",
       cam_csv + ":3: field 'timestamp': 100 is not after the previous row's 100"},
      {"CameraCsvMissing", "mav0/cam_left/data.csv", "<delete>",
       cam_csv + ": missing (each camera lists its frames there)"},
      {"TbsTooShort", "mav0/cam_left/sensor.yaml",
       replace_line(kSensorYaml, 6, "  data: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0]"),
       yaml + ":6: field 'T_BS.data': expected 16 numbers, got 12"},
      {"TbsNotARotation", "mav0/cam_left/sensor.yaml",
       replace_line(kSensorYaml, 6, "  data: [2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]"),
       yaml + ":6: field 'T_BS.data': the rotation part is not a rotation (orthonormal, "
              "determinant +1)"},
      {"TbsBadLastRow", "mav0/cam_left/sensor.yaml",
       replace_line(kSensorYaml, 6, "  data: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 1]"),
       yaml + ":6: field 'T_BS.data': last row must be [0, 0, 0, 1]"},
      {"TbsMissing", "mav0/cam_left/sensor.yaml",
       replace_line(replace_line(replace_line(replace_line(kSensorYaml, 6, ""), 5, ""), 4, ""), 3,
                    ""),
       yaml + ":1: field 'T_BS': missing"},
      {"RateNotANumber", "mav0/cam_left/sensor.yaml", replace_line(kSensorYaml, 7, "rate_hz: fast"),
       yaml + ":7: field 'rate_hz': expected a number, got 'fast'"},
      {"ResolutionMissing", "mav0/cam_left/sensor.yaml", replace_line(kSensorYaml, 8, ""),
       yaml + ":1: field 'resolution': missing"},
      {"ResolutionNotIntegers", "mav0/cam_left/sensor.yaml",
       replace_line(kSensorYaml, 8, "resolution: [32.5, 24]"),
       yaml + ":8: field 'resolution': width must be a whole number of pixels in 1..16384, got "
              "'32.5'"},
      // Range-checked before the cast to int (1e20 as an int is undefined behaviour).
      {"ResolutionHuge", "mav0/cam_left/sensor.yaml",
       replace_line(kSensorYaml, 8, "resolution: [1e20, 24]"),
       yaml + ":8: field 'resolution': width must be a whole number of pixels in 1..16384, got "
              "'1e20'"},
      {"ResolutionIntOverflow", "mav0/cam_left/sensor.yaml",
       replace_line(kSensorYaml, 8, "resolution: [32, 4294967320]"),
       yaml + ":8: field 'resolution': height must be a whole number of pixels in 1..16384, got "
              "'4294967320'"},
      {"ResolutionNegative", "mav0/cam_left/sensor.yaml",
       replace_line(kSensorYaml, 8, "resolution: [32, -24]"),
       yaml + ":8: field 'resolution': height must be a whole number of pixels in 1..16384, got "
              "'-24'"},
      {"ResolutionNaN", "mav0/cam_left/sensor.yaml",
       replace_line(kSensorYaml, 8, "resolution: [.nan, 24]"),
       yaml + ":8: field 'resolution[0]': expected a number, got '.nan'"},
      {"ResolutionTooManyPixels", "mav0/cam_left/sensor.yaml",
       replace_line(kSensorYaml, 8, "resolution: [16384, 16384]"),
       yaml + ":8: field 'resolution': 16384x16384 is larger than 64 Mpx"},
      {"UnsupportedModel", "mav0/cam_left/sensor.yaml",
       replace_line(kSensorYaml, 9, "camera_model: ds"),
       yaml + ":9: field 'camera_model': unsupported 'ds' (Vireo reads pinhole and omni)"},
      {"OmniNeedsXi", "mav0/cam_left/sensor.yaml",
       replace_line(kSensorYaml, 9, "camera_model: omni"),
       yaml + ":10: field 'intrinsics': expected 5 numbers (xi, fu, fv, cu, cv) for omni, got 4"},
      {"ZeroFocal", "mav0/cam_left/sensor.yaml",
       replace_line(kSensorYaml, 10, "intrinsics: [0, 30, 15.5, 11.5]"),
       yaml + ":10: field 'intrinsics': a focal length is 0"},
      {"UnsupportedDistortion", "mav0/cam_left/sensor.yaml",
       replace_line(kSensorYaml, 11, "distortion_model: equidistant"),
       yaml + ":11: field 'distortion_model': unsupported 'equidistant' (Vireo reads "
              "radial-tangential and none)"},
      {"DistortionCount", "mav0/cam_left/sensor.yaml",
       replace_line(kSensorYaml, 12, "distortion_coefficients: [0, 0, 0]"),
       yaml + ":12: field 'distortion_coefficients': expected 4 numbers, got 3"},
      {"NotACamera", "mav0/cam_left/sensor.yaml", replace_line(kSensorYaml, 1, "sensor_type: cam"),
       yaml + ":1: field 'sensor_type': expected camera, got 'cam'"},
      {"MaskMissing", "mav0/cam_left/sensor.yaml", masked,
       yaml + ":13: field 'mask': mask.png does not exist"},
      {"SensorYamlMissing", "mav0/cam_left/sensor.yaml", "<delete>",
       yaml + ": missing (a camera folder needs its calibration)"},
      {"StateNaN", "mav0/state_groundtruth_estimate0/data.csv",
       shdr + "100,0,0,-5,1,0,0,0\n200,0,0,-5,1,nan,0,0\n",
       truth + ":3: field 'q_RS_x': 'nan' is not a finite number"},
      {"StateQuaternionNorm", "mav0/state_groundtruth_estimate0/data.csv",
       shdr + "100,0,0,-5,0.5,0,0,0\n",
       truth + ":2: field 'q_RS_w': quaternion (w, x, y, z) has norm 0.5, expected 1"},
      {"StateColumns", "mav0/state_groundtruth_estimate0/data.csv", shdr + "100,0,0,-5,1,0,0,0,1\n",
       truth + ":2: field 'v_RS_R_y': missing (row has 9 columns, expected 8, 11 or 17)"},
      {"StateNegativeStamp", "mav0/state_groundtruth_estimate0/data.csv",
       shdr + "-100,0,0,-5,1,0,0,0\n", truth + ":2: field 'timestamp': '-100' is less than 0"},
      {"PanTiltColumns", "mav0/pantilt0/data.csv", "#timestamp [ns],pan,tilt\n100,0.1,0.2,3\n",
       "mav0/pantilt0/data.csv:2: field 'tilt_cmd': missing (row has 4 columns, expected 3 or 5)"},
      {"GpsNotANumber", "mav0/gps0/data.csv", "#t\n100,1,2,x\n",
       "mav0/gps0/data.csv:2: field 'p_z': 'x' is not a number"},
  };
}

class BadDataset : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadDataset, IsRejectedAtOpenWithFileLineAndField) {
  TempDir dir("bad");
  make_valid(dir.path());
  const BadFile& b = GetParam();
  if (b.content == "<delete>") {
    fs::remove(dir.path() / b.file);
  } else {
    write_file(dir.path() / b.file, b.content);
  }
  auto r = DatasetReader::open(dir.path());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), (dir.path() / b.error).string());
}

INSTANTIATE_TEST_SUITE_P(Dataset, BadDataset, ::testing::ValuesIn(bad_files()),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Dataset, TheValidBaseOfTheBadCasesOpens) {
  TempDir dir("valid");
  make_valid(dir.path());
  auto r = DatasetReader::open(dir.path());
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r->frame_count(), 2u);
}

TEST(Dataset, AnAbsoluteFileNameIsRefused) {
  TempDir dir("absolute");
  make_valid(dir.path());
  const fs::path csv = dir.path() / "mav0/cam_left/data.csv";
  const std::string target = (dir.path() / "mav0/cam_left/data/200.png").string();  // exists
  write_file(csv, "#timestamp [ns],filename\n100,100.png\n200," + target + "\n");
  auto r = DatasetReader::open(dir.path());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), csv.string() + ":3: field 'filename': " + target +
                           " is an absolute path (names are relative to data/)");
}

TEST(Dataset, MaskWhoseHeaderClaimsAHugeSizeIsNamedNotAllocated) {
  TempDir dir("mask-huge");
  make_valid(dir.path());
  write_file(dir.path() / "mav0/cam_left/sensor.yaml",
             std::string(kSensorYaml) + "mask: mask.png\n");
  test::write_png_claiming(dir.path() / "mav0/cam_left/mask.png", 100000, 100000);
  auto r = DatasetReader::open(dir.path());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), (dir.path() / "mav0/cam_left/sensor.yaml").string() +
                           ":13: field 'mask': mask.png is 100000x100000, expected the resolution "
                           "32x24");
}

// --- frames against sensor.yaml's resolution ----------------------------------------------------

// Replays `dir` to the end: the frames it gave, and the reader's error.
std::pair<int, std::string> replay(const fs::path& dir) {
  auto r = DatasetReader::open(dir);
  if (!r.ok()) return {-1, r.error()};
  int frames = 0;
  while (auto e = r->next()) frames += std::holds_alternative<Frame>(*e);
  return {frames, r->error()};
}

TEST(Dataset, FrameWhoseHeaderClaimsAHugeSizeStopsTheReplayBeforeAllocating) {
  TempDir dir("frame-huge");
  make_valid(dir.path());
  const fs::path bad = dir.path() / "mav0/cam_left/data/200.png";
  test::write_png_claiming(bad, 1000000, 1000000);  // libpng's limit: 1 TB of grey
  EXPECT_EQ(replay(dir.path()),
            std::make_pair(1, bad.string() + ": 1000000x1000000, sensor.yaml says 32x24"));
  test::write_png_claiming(bad, 100000, 100000);  // 10 GB: may be granted, then filled
  EXPECT_EQ(replay(dir.path()),
            std::make_pair(1, bad.string() + ": 100000x100000, sensor.yaml says 32x24"));
  test::write_png_claiming(bad, 0x7fffffff, 24);  // beyond libpng's own limit
  const auto [frames, error] = replay(dir.path());
  EXPECT_EQ(frames, 1);
  EXPECT_EQ(error.rfind(bad.string() + ": not a readable image (", 0), 0u) << error;
}

TEST(Dataset, FrameOfAnotherSizeThanTheCameraStopsTheReplay) {
  TempDir dir("frame-size");
  make_valid(dir.path());
  const fs::path bad = dir.path() / "mav0/cam_left/data/200.png";
  cv::imwrite(bad.string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(1, 2, 3)));
  EXPECT_EQ(replay(dir.path()),
            std::make_pair(1, bad.string() + ": 64x48, sensor.yaml says 32x24"));
}

TEST(Dataset, JpegFramesAreCheckedAgainstTheCameraToo) {
  TempDir dir("frame-jpeg");
  make_valid(dir.path());
  const fs::path cam = dir.path() / "mav0/cam_left";
  write_file(cam / "data.csv", "#timestamp [ns],filename\n100,100.png\n200,200.jpg\n");
  test::write_jpeg_claiming(cam / "data/200.jpg", 60000, 60000);
  EXPECT_EQ(replay(dir.path()), std::make_pair(1, (cam / "data/200.jpg").string() +
                                                      ": 60000x60000, sensor.yaml says 32x24"));
  test::write_jpeg_claiming(cam / "data/200.jpg", 64, 48);
  EXPECT_EQ(replay(dir.path()),
            std::make_pair(1, (cam / "data/200.jpg").string() + ": 64x48, sensor.yaml says 32x24"));
  test::write_jpeg_claiming(cam / "data/200.jpg", 32, 24);  // the camera's size: replays
  EXPECT_EQ(replay(dir.path()), std::make_pair(2, std::string()));
}

TEST(ReadPng, RefusesAHugeHeaderBeforeAllocating) {
  TempDir dir("png-huge");
  const fs::path p = dir.path() / "huge.png";
  test::write_png_claiming(p, 100000, 100000);
  std::string why;
  cv::Size claimed;
  EXPECT_TRUE(read_png(p, &why, {}, &claimed).empty());
  EXPECT_EQ(why, "100000x100000 is larger than 64 Mpx");
  EXPECT_EQ(claimed, cv::Size(100000, 100000));
  EXPECT_TRUE(read_png(p, &why, cv::Size(32, 24)).empty());
  EXPECT_EQ(why, "100000x100000, expected 32x24");
  test::write_png_claiming(p, 32, 24);  // the patch itself keeps a valid file
  const cv::Mat ok = read_png(p, &why, cv::Size(32, 24), &claimed);
  EXPECT_EQ(ok.size(), cv::Size(32, 24));
  EXPECT_EQ(ok.at<std::uint8_t>(0, 0), 7);
}

TEST(Dataset, MaskOfTheWrongSizeIsNamed) {
  TempDir dir("mask");
  make_valid(dir.path());
  write_file(dir.path() / "mav0/cam_left/sensor.yaml",
             std::string(kSensorYaml) + "mask: mask.png\n");
  cv::imwrite((dir.path() / "mav0/cam_left/mask.png").string(),
              cv::Mat(10, 10, CV_8UC1, cv::Scalar(255)));
  auto r = DatasetReader::open(dir.path());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), (dir.path() / "mav0/cam_left/sensor.yaml").string() +
                           ":13: field 'mask': mask.png is 10x10, expected the resolution 32x24");
}

TEST(Dataset, YamlSyntaxErrorsNameTheLine) {
  TempDir dir("syntax");
  make_valid(dir.path());
  write_file(dir.path() / "mav0/cam_left/sensor.yaml",
             replace_line(kSensorYaml, 8, "resolution: [32, 24"));
  auto r = DatasetReader::open(dir.path());
  ASSERT_FALSE(r.ok());
  const std::string prefix = (dir.path() / "mav0/cam_left/sensor.yaml").string() + ":";
  EXPECT_EQ(r.error().rfind(prefix, 0), 0u) << r.error();
  EXPECT_NE(r.error().find(": not valid YAML: "), std::string::npos) << r.error();
}

TEST(Dataset, NotADatasetAtAll) {
  TempDir dir("empty");
  auto r = DatasetReader::open(dir.path());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), dir.str() + ": no mav0 folder (not an ASL/EuRoC dataset)");
  fs::create_directories(dir.path() / "mav0/imu0");
  r = DatasetReader::open(dir.path());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), (dir.path() / "mav0").string() +
                           ": no camera folders (mav0/<name>/sensor.yaml with camera_model)");
  r = DatasetReader::open(dir.path() / "nowhere");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), (dir.path() / "nowhere").string() + ": no such directory");
}

TEST(Dataset, UnreadableImageStopsTheReplayWithTheReason) {
  TempDir dir("corrupt");
  make_valid(dir.path());
  write_file(dir.path() / "mav0/cam_left/data/200.png", "not a png");
  auto r = DatasetReader::open(dir.path());
  ASSERT_TRUE(r.ok()) << r.error();
  int frames = 0;
  while (auto e = r->next()) frames += std::holds_alternative<Frame>(*e);
  EXPECT_EQ(frames, 1);
  EXPECT_EQ(r->error(), (dir.path() / "mav0/cam_left/data/200.png").string() +
                            ": not a readable image (not a PNG file)");
}

}  // namespace
}  // namespace vireo::io
