// Image sequences as datasets (io/sequence_import.h) and JPEG frames (io/jpeg.h): a folder of
// numbered JPEGs, as UAV123 ships it, replays through DatasetReader with the frames decoded.
#include <gtest/gtest.h>

#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "io/dataset.h"
#include "io/jpeg.h"
#include "io/sequence_import.h"
#include "test_support.h"

namespace vireo::io {

using sensor::Frame;

using sensor::CameraInfo;
namespace {

cv::Mat pattern(int seed) {
  cv::Mat m(72, 128, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  cv::blur(m, m, cv::Size(5, 5));  // JPEG keeps smooth content close
  return m;
}

void write_jpeg(const fs::path& p, const cv::Mat& image) {
  std::vector<std::uint8_t> bytes;
  ASSERT_EQ(encode_jpeg(image, 95, bytes), "");
  test::write_file(p, std::string(bytes.begin(), bytes.end()));
}

double mean_abs_diff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  return cv::mean(d.reshape(1))[0];
}

/// The largest difference from OpenCV's own decoder (imgcodecs) on the same file.
double max_diff_from_opencv(const cv::Mat& ours, const fs::path& file, int flags) {
  const cv::Mat theirs = cv::imread(file.string(), flags);
  if (theirs.size() != ours.size() || theirs.type() != ours.type()) return 1e9;
  double m;
  cv::minMaxLoc(cv::abs(ours.reshape(1) - theirs.reshape(1)), nullptr, &m);
  return m;
}

TEST(Jpeg, ReadsBackWhatItEncodedInColourAndGrey) {
  test::TempDir tmp("jpeg");
  const cv::Mat bgr = pattern(1);
  cv::Mat grey;
  cv::extractChannel(bgr, grey, 1);
  write_jpeg(tmp.path() / "c.jpg", bgr);
  write_jpeg(tmp.path() / "g.jpg", grey);
  std::string why;
  const cv::Mat c = read_jpeg(tmp.path() / "c.jpg", &why);
  ASSERT_FALSE(c.empty()) << why;
  EXPECT_EQ(c.type(), CV_8UC3);
  EXPECT_EQ(c.size(), bgr.size());
  // Decoded as OpenCV decodes it (to the grey level), and near the original (4:2:0 chroma).
  EXPECT_LE(max_diff_from_opencv(c, tmp.path() / "c.jpg", cv::IMREAD_COLOR), 1.0);
  EXPECT_LT(mean_abs_diff(c, bgr), 8.0);
  const cv::Mat g = read_jpeg(tmp.path() / "g.jpg", &why);
  ASSERT_FALSE(g.empty()) << why;
  EXPECT_EQ(g.type(), CV_8UC1);
  EXPECT_LE(max_diff_from_opencv(g, tmp.path() / "g.jpg", cv::IMREAD_GRAYSCALE), 1.0);
  EXPECT_LT(mean_abs_diff(g, grey), 2.0);
}

TEST(Jpeg, RefusesMissingEmptyAndCorruptFilesWithTheReason) {
  test::TempDir tmp("jpeg-bad");
  std::string why;
  EXPECT_TRUE(read_jpeg(tmp.path() / "none.jpg", &why).empty());
  EXPECT_EQ(why, "cannot open");
  test::write_file(tmp.path() / "empty.jpg", "");
  EXPECT_TRUE(read_jpeg(tmp.path() / "empty.jpg", &why).empty());
  EXPECT_EQ(why, "empty file");
  test::write_file(tmp.path() / "text.jpg", "this is not a JPEG file at all");
  EXPECT_TRUE(read_jpeg(tmp.path() / "text.jpg", &why).empty());
  EXPECT_NE(why.find("jpeg: "), std::string::npos) << why;
  // A real file cut in half: libjpeg's error comes back, no crash, no partial image.
  write_jpeg(tmp.path() / "whole.jpg", pattern(2));
  const std::string bytes = test::read_file(tmp.path() / "whole.jpg");
  test::write_file(tmp.path() / "half.jpg", bytes.substr(0, 40));
  EXPECT_TRUE(read_jpeg(tmp.path() / "half.jpg", &why).empty());
  EXPECT_NE(why.find("jpeg: "), std::string::npos) << why;
}

TEST(SequenceImport, NumberedJpegsReplayAsAOneCameraDataset) {
  test::TempDir tmp("sequence");
  const fs::path frames = tmp.path() / "img";
  fs::create_directories(frames);
  std::vector<cv::Mat> written;
  for (int i = 3; i >= 1; --i) {  // written out of order: the import sorts by name
    written.insert(written.begin(), pattern(10 + i));
    write_jpeg(frames / ("00000" + std::to_string(i) + ".jpg"), written.front());
  }
  SequenceImport imp;
  imp.frames_dir = frames;
  imp.out_dir = tmp.path() / "dataset";
  imp.rate_hz = 10;
  const auto n = import_sequence(imp);
  ASSERT_TRUE(n) << n.error();
  EXPECT_EQ(*n, 3);

  auto data = DatasetReader::open(imp.out_dir);
  ASSERT_TRUE(data) << data.error();
  ASSERT_EQ(data->cameras().size(), 1u);
  const CameraInfo& cam = data->cameras()[0];
  EXPECT_EQ(cam.name, "cam_track");
  EXPECT_EQ(cam.width, 128);
  EXPECT_EQ(cam.height, 72);
  EXPECT_DOUBLE_EQ(cam.rate_hz, 10);
  EXPECT_FALSE(cam.pantilt.has_value());  // no platform: the agent tracks without servoing
  ASSERT_EQ(data->frames(0).size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(data->frames(0)[i].stamp_ns, i * 100'000'000LL);
  int k = 0;
  while (auto e = data->next()) {
    const auto* f = std::get_if<Frame>(&*e);
    ASSERT_NE(f, nullptr);
    ASSERT_EQ(f->image.size(), written[k].size());
    EXPECT_LT(mean_abs_diff(f->image, written[k]), 8.0) << "frame " << k;
    ++k;
  }
  EXPECT_EQ(k, 3) << data->error();

  // The same output again, an empty folder, a bad rate: refused with the reason.
  const auto again = import_sequence(imp);
  ASSERT_FALSE(again);
  EXPECT_NE(again.error().find("exists already"), std::string::npos) << again.error();
  fs::create_directories(tmp.path() / "empty");
  SequenceImport none = imp;
  none.frames_dir = tmp.path() / "empty";
  none.out_dir = tmp.path() / "d2";
  const auto empty = import_sequence(none);
  ASSERT_FALSE(empty);
  EXPECT_NE(empty.error().find("no .jpg"), std::string::npos) << empty.error();
  SequenceImport bad_rate = imp;
  bad_rate.out_dir = tmp.path() / "d3";
  bad_rate.rate_hz = 0;
  const auto rate = import_sequence(bad_rate);
  ASSERT_FALSE(rate);
  EXPECT_NE(rate.error().find("not a frame rate"), std::string::npos) << rate.error();
}

}  // namespace
}  // namespace vireo::io
