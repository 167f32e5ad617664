// Issue 3's bar: a dataset recorded from the `manual` scenario for 30 s passes an independent
// geometric check of its omni images against cv::omnidir (horizon offset spread <= 2 px around the
// ring). The check (omni_horizon_check.h) reads the files itself and projects with OpenCV only.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>

#include "io/omni_horizon_check.h"
#include "io/sources.h"
#include "io/test_support.h"
#include "sim/source.h"

namespace vireo::io {

using sim::load_scenario;
using sim::SimulatorSource;
namespace {

// Records `seconds` of a scenario with only the omni camera (and the state streams) on.
void record_omni(const std::string& scenario, double seconds, const fs::path& dir) {
  auto s = load_scenario(scenario, VIREO_SCENARIO_DIR);
  ASSERT_TRUE(s.ok()) << s.error();
  for (auto& c : s->cameras) c.enabled = c.name == "cam_omni";
  sim::SimulatorOptions o;
  o.seed = 1;
  o.duration_s = seconds;
  SimulatorSource src(*s, o);
  auto w = DatasetWriter::create(dir, src.cameras());
  ASSERT_TRUE(w.ok()) << w.error();
  while (auto e = src.next()) ASSERT_FALSE((*w)->write(*e));
  ASSERT_FALSE((*w)->close());
}

class OmniHorizon : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("horizon");
    record_omni("manual", 30.0, dir_->path());
  }
  static void TearDownTestSuite() { delete dir_; }
  static test::TempDir* dir_;
};
test::TempDir* OmniHorizon::dir_ = nullptr;

TEST_F(OmniHorizon, ManualFlightOf30sPassesTheCheckAgainstCvOmnidir) {
  const auto r = check::check_omni_horizon(dir_->path());
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.frames.size(), 450u);  // every frame measured
  std::printf(
      "[ figures  ] %zu frames: spread P5..P95 median %.2f px, P95 %.2f px, max %.2f px; "
      "max range %.2f px; median offset %+.2f px\n",
      r.frames.size(), r.median_spread_px, r.p95_spread_px, r.max_spread_px, r.max_range_px,
      r.median_offset_px);
  RecordProperty("max_spread_px", std::to_string(r.max_spread_px));
  RecordProperty("max_range_px", std::to_string(r.max_range_px));
  EXPECT_LE(r.max_spread_px, 2.0);
  EXPECT_LT(std::abs(r.median_offset_px), 1.0);
  for (const auto& f : r.frames) EXPECT_GE(f.lines, 100) << f.stamp_ns;  // most of the ring seen
}

TEST_F(OmniHorizon, TheCheckSeesAOneDegreeCalibrationError) {
  // The same images with T_BS rolled by 1 deg in sensor.yaml: the horizon the check predicts moves
  // by ~2.8 px on one side and the other way on the other, so the spread must fail the bar.
  const fs::path yaml = dir_->path() / "mav0/cam_omni/sensor.yaml";
  const std::string original = test::read_file(yaml);
  const double c = std::cos(geometry::rad(1)), s = std::sin(geometry::rad(1));
  std::ostringstream data;
  data << "data: [1, 0, 0, 0, 0, " << c << ", " << -s << ", 0, 0, " << s << ", " << c
       << ", 0.3, 0, 0, 0, 1]";
  const std::string tilted =
      std::regex_replace(original, std::regex("data: \\[[^\\]]*\\]"), data.str(),
                         std::regex_constants::format_first_only);
  ASSERT_NE(tilted, original);
  test::write_file(yaml, tilted);
  check::HorizonOptions o;
  o.max_frames = 30;
  const auto r = check::check_omni_horizon(dir_->path(), o);
  test::write_file(yaml, original);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_GT(r.median_spread_px, 3.0);
}

}  // namespace
}  // namespace vireo::io
