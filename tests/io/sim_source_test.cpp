// The simulator through the FrameSource interface, recorded into a dataset and replayed: the same
// frames (byte-identical images) and the same states; the same seed gives identical dataset
// bytes. Also the source specs, scenario loading, the video-file source and pacing.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <chrono>

#include "io/sources.h"
#include "io/test_support.h"
#include "sim/source.h"

namespace vireo::io {

using sim::scenario_names;

using sensor::CameraInfo;
using sensor::OnboardSample;
using sensor::PanTiltSample;
using sensor::TruthSample;
namespace {

using sensor::Frame;
using sensor::FrameSource;
using sim::load_scenario;
using sim::SimulatorSource;
using test::TempDir;

sim::Scenario scenario(const std::string& name) {
  auto s = load_scenario(name, VIREO_SCENARIO_DIR);
  if (!s.ok()) ADD_FAILURE() << s.error();
  return s.ok() ? *s : sim::default_scenario();
}

sim::SimulatorOptions options(double duration_s, std::uint64_t seed) {
  sim::SimulatorOptions o;
  o.duration_s = duration_s;
  o.seed = seed;
  return o;
}

void record(FrameSource& src, const fs::path& dir) {
  auto w = DatasetWriter::create(dir, src.cameras());
  ASSERT_TRUE(w.ok()) << w.error();
  while (auto e = src.next()) ASSERT_FALSE((*w)->write(*e));
  ASSERT_FALSE((*w)->close());
}

TEST(SimulatorSource, CamerasCarryTheRigCalibration) {
  SimulatorSource src(scenario("manual"), options(0.1, 1));
  const auto& cams = src.cameras();
  ASSERT_EQ(cams.size(), 4u);
  EXPECT_EQ(cams[0].name, "cam_omni");
  EXPECT_EQ(cams[0].model, CameraInfo::Model::omni);
  ASSERT_EQ(cams[0].intrinsics.size(), 5u);
  EXPECT_NEAR(cams[0].intrinsics[0], 0.9952, 1e-4);  // the paper's hyperbolic mirror
  EXPECT_EQ(cams[0].mask.type(), CV_8UC1);
  EXPECT_EQ(cams[0].mask.cols, 640);
  EXPECT_GT(cv::countNonZero(cams[0].mask), 640 * 480 / 4);
  EXPECT_LT(cv::countNonZero(cams[0].mask), 640 * 480);
  EXPECT_EQ(cams[3].name, "cam_track");
  ASSERT_TRUE(cams[3].pantilt.has_value());
  // The mount reproduces T_BS at pan = tilt = 0.
  EXPECT_TRUE(cams[3].pantilt->body_T_camera(0, 0).isApprox(cams[3].body_T_sensor, 1e-12));
  EXPECT_EQ(src.description(), "sim:manual (seed 1)");
  ASSERT_NE(src.actuators(), nullptr);
}

TEST(SimulatorSource, RecordedDatasetReplaysToTheSameFramesAndStates) {
  TempDir dir("replay");
  {
    SimulatorSource src(scenario("manual"), options(1.0, 5));
    record(src, dir.path());
  }
  auto replay = DatasetSource::open(dir.path());
  ASSERT_TRUE(replay.ok()) << replay.error();
  SimulatorSource live(scenario("manual"), options(1.0, 5));
  ASSERT_EQ((*replay)->cameras().size(), live.cameras().size());
  for (std::size_t i = 0; i < live.cameras().size(); ++i) {
    EXPECT_EQ((*replay)->cameras()[i].name, live.cameras()[i].name);
    EXPECT_EQ((*replay)->cameras()[i].intrinsics, live.cameras()[i].intrinsics);
    EXPECT_EQ((*replay)->cameras()[i].body_T_sensor.matrix(),
              live.cameras()[i].body_T_sensor.matrix());
  }
  EXPECT_EQ(cv::norm((*replay)->cameras()[0].mask, live.cameras()[0].mask, cv::NORM_INF), 0);
  int frames = 0, states = 0;
  for (;;) {
    auto a = live.next();
    auto b = (*replay)->next();
    ASSERT_EQ(a.has_value(), b.has_value());
    if (!a) break;
    ASSERT_EQ(a->index(), b->index());
    ASSERT_EQ(stamp_ns(*a), stamp_ns(*b));
    if (const auto* f = std::get_if<Frame>(&*a)) {
      const auto& g = std::get<Frame>(*b);
      ASSERT_EQ(f->camera, g.camera);
      ASSERT_EQ(f->camera_index, g.camera_index);
      ASSERT_EQ(f->image.type(), g.image.type());
      ASSERT_EQ(f->image.size(), g.image.size());
      ASSERT_EQ(cv::norm(f->image, g.image, cv::NORM_INF), 0) << f->camera << " " << f->stamp_ns;
      ++frames;
    } else if (const auto* t = std::get_if<TruthSample>(&*a)) {
      const auto& u = std::get<TruthSample>(*b);
      ASSERT_EQ(t->world_p_m, u.world_p_m);
      ASSERT_EQ(t->world_q_body.coeffs(), u.world_q_body.coeffs());
      ASSERT_EQ(t->world_v_mps, u.world_v_mps);
      ASSERT_EQ(t->gyro_bias_radps, u.gyro_bias_radps);
      ++states;
    } else if (const auto* o = std::get_if<OnboardSample>(&*a)) {
      const auto& u = std::get<OnboardSample>(*b);
      ASSERT_EQ(o->world_p_m, u.world_p_m);
      ASSERT_EQ(o->world_q_body.coeffs(), u.world_q_body.coeffs());
      ++states;
    } else if (const auto* p = std::get_if<PanTiltSample>(&*a)) {
      ASSERT_EQ(p->pan_rad, std::get<PanTiltSample>(*b).pan_rad);
      ASSERT_EQ(p->tilt_rad, std::get<PanTiltSample>(*b).tilt_rad);
    }
  }
  EXPECT_EQ(frames, 15 + 15 + 15 + 30);
  EXPECT_EQ(states, 200 + 100);
}

TEST(SimulatorSource, SameSeedGivesIdenticalDatasetBytes) {
  TempDir a("det-a"), b("det-b"), c("det-c");
  for (const auto& [dir, seed] : {std::pair{&a, 9}, std::pair{&b, 9}, std::pair{&c, 10}}) {
    SimulatorSource src(scenario("hover-static-target"), options(0.5, seed));
    record(src, dir->path());
  }
  const auto ha = test::hash_tree(a.path()), hb = test::hash_tree(b.path()),
             hc = test::hash_tree(c.path());
  // 4 cameras x (sensor.yaml, data.csv) + the omni mask, 0.5 s of images (15, 15, 15, 30 Hz),
  // truth, onboard, gps and pan-tilt.
  EXPECT_EQ(ha.size(), 4 * 2 + 1 + (8 + 8 + 8 + 15) + 4);
  EXPECT_EQ(ha, hb);
  int differ = 0;
  for (const auto& [file, h] : ha) differ += hc.count(file) && hc.at(file) != h;
  EXPECT_GT(differ, 30);  // another seed: other noise in every image, other sensor errors
}

TEST(SimulatorSource, ActuatorCommandsReachTheSimulator) {
  sim::Scenario s = scenario("hover-static-target");
  sim::SimulatorOptions o = options(2.0, 1);
  o.render = false;
  SimulatorSource src(s, o);
  src.actuators()->command_pantilt(0, 255);  // pan -90, tilt straight down
  PanTiltSample last;
  while (auto e = src.next()) {
    if (const auto* p = std::get_if<PanTiltSample>(&*e)) last = *p;
  }
  EXPECT_NEAR(geometry::deg(last.pan_rad), -90, 0.01);
  EXPECT_NEAR(geometry::deg(last.tilt_rad), 90, 0.01);
}

TEST(SourceSpec, ParsesTheCommandLineForms) {
  EXPECT_EQ(parse_source_spec("sim")->kind, SourceSpec::Kind::sim);
  auto d = parse_source_spec("dataset:/data/run 1");
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->kind, SourceSpec::Kind::dataset);
  EXPECT_EQ(d->target, "/data/run 1");
  EXPECT_EQ(parse_source_spec("v4l2:/dev/video2")->target, "/dev/video2");
  EXPECT_EQ(parse_source_spec("video:flight.mp4")->kind, SourceSpec::Kind::video);
  EXPECT_EQ(parse_source_spec("dataset:").error(), "dataset: needs a directory: dataset:DIR");
  EXPECT_EQ(parse_source_spec("camera").error(),
            "unknown source 'camera': expected sim, dataset:DIR, v4l2:/dev/videoN or video:FILE");
}

TEST(Scenarios, LoadByNameOrPathAndListTheKnownOnes) {
  const auto names = scenario_names(VIREO_SCENARIO_DIR);
  for (const char* n :
       {"hover-static-target", "manual", "stereo-survey", "track-van", "waypoints"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
  EXPECT_TRUE(load_scenario(std::string(VIREO_SCENARIO_DIR) + "/manual.yaml", "/nowhere").ok());
  auto bad = load_scenario("acrobatics", VIREO_SCENARIO_DIR);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(
      bad.error().rfind("unknown scenario 'acrobatics' (known: hover-static-target, manual, ", 0),
      0u)
      << bad.error();
}

TEST(VideoSource, ReadsAVideoFileAsOneCamera) {
  TempDir dir("video");
  const std::string file = (dir.path() / "clip.avi").string();
  {
    cv::VideoWriter w(file, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25,
                      cv::Size(160, 120));
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 10; ++i) w.write(cv::Mat(120, 160, CV_8UC3, cv::Scalar(i * 20, 100, 50)));
  }
  auto src = VideoSource::open(file, false, "cam_video");
  ASSERT_TRUE(src.ok()) << src.error();
  ASSERT_EQ((*src)->cameras().size(), 1u);
  EXPECT_EQ((*src)->cameras()[0].name, "cam_video");
  EXPECT_EQ((*src)->cameras()[0].width, 160);
  int n = 0;
  std::int64_t prev = -1;
  while (auto e = (*src)->next()) {
    const auto& f = std::get<Frame>(*e);
    EXPECT_EQ(f.image.cols, 160);
    EXPECT_GT(f.stamp_ns, prev);
    prev = f.stamp_ns;
    ++n;
  }
  EXPECT_EQ(n, 10);
  EXPECT_TRUE((*src)->error().empty());
  EXPECT_EQ(VideoSource::open((dir.path() / "none.avi").string(), false).error(),
            "video:" + (dir.path() / "none.avi").string() + ": no such file");
}

TEST(PacedSource, HandsOutEventsNoFasterThanTheirStamps) {
  sim::SimulatorOptions o = options(0.5, 1);
  o.render = false;
  PacedSource paced(std::make_unique<SimulatorSource>(scenario("manual"), o), 2.0);  // 0.5 s at 2x
  const auto t0 = std::chrono::steady_clock::now();
  int n = 0;
  while (paced.next()) ++n;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(n, 100);
  EXPECT_GE(elapsed, 0.24);  // last stamp 0.495 s / 2
}

}  // namespace
}  // namespace vireo::io
