// Issue 13, part 4: corner refinement chosen by what it does on real photographs. The images are
// OpenCV's own calibration set (opencv-doc: left01..14.jpg and right01..14.jpg, a real 640x480
// camera pair, a 9x6 board; /usr/share/doc/opencv-doc/examples/data). No real catadioptric set is
// available here (docs/calibration.md); cv::omnidir's unified model describes these lenses too
// (xi near 0). For each refinement the same corners go to vireo-calibrate's calibrate_omni and,
// independently, to cv::omnidir::calibrate and cv::calibrateCamera; then the vireo-calibrate
// program itself on the same photographs.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include <opencv2/calib3d.hpp>
#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/imgcodecs.hpp>

#include "calibrate/board.h"
#include "calibrate/omni.h"

namespace vireo::calibrate {
namespace {

const Board kBoard{9, 6, 0.025};

std::vector<View> real_views(const std::string& side, Refinement refinement) {
  std::vector<View> views;
  for (int i = 1; i <= 14; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%s%02d.jpg", side.c_str(), i);
    const std::filesystem::path file = std::filesystem::path(VIREO_OPENCV_DOC_DATA) / name;
    if (!std::filesystem::exists(file)) continue;  // left10.jpg is not in the set
    const cv::Mat image = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
    EXPECT_FALSE(image.empty()) << file;
    auto corners = find_board(image, kBoard, refinement);
    if (corners) views.push_back({name, *corners});
  }
  return views;
}

struct Figures {
  double vireo_rms_px = 0, omnidir_rms_px = 0, pinhole_rms_px = 0;
  int views = 0;
};

// The same corners and views through the product and through OpenCV directly.
Figures calibrate_all(const std::vector<View>& views) {
  Figures f;
  f.views = static_cast<int>(views.size());
  const cv::Size size(640, 480);
  auto ours = calibrate_omni(views, kBoard, size, {});
  EXPECT_TRUE(ours) << ours.error();
  if (ours) f.vireo_rms_px = ours->rms_px;

  const std::vector<cv::Point3d> board = object_points(kBoard);
  std::vector<cv::Mat> object, image;
  std::vector<std::vector<cv::Point3f>> object_f;
  std::vector<std::vector<cv::Point2f>> image_f;
  for (const View& v : views) {
    object.push_back(cv::Mat(board, true).reshape(3, 1));
    image.push_back(cv::Mat(v.corners, true).reshape(2, 1));
    object_f.emplace_back(board.begin(), board.end());
    image_f.emplace_back(v.corners.begin(), v.corners.end());
  }
  cv::Mat K, xi, D, idx;
  std::vector<cv::Mat> rvecs, tvecs;
  f.omnidir_rms_px = cv::omnidir::calibrate(
      object, image, size, K, xi, D, rvecs, tvecs, cv::omnidir::CALIB_FIX_SKEW,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 300, 1e-10), idx);
  cv::Mat Kp, Dp;
  std::vector<cv::Mat> rp, tp;
  f.pinhole_rms_px = cv::calibrateCamera(object_f, image_f, size, Kp, Dp, rp, tp);
  return f;
}

std::string run_tool(const std::string& args) {
  std::string out;
  FILE* p = popen((std::string(VIREO_CALIBRATE_PATH) + " " + args + " 2>&1").c_str(), "r");
  if (!p) return out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  pclose(p);
  return out;
}

void print(const char* what, const Figures& f) {
  std::printf(
      "%-28s %2d views: vireo-calibrate %.4f px, cv::omnidir %.4f px, "
      "cv::calibrateCamera %.4f px RMS\n",
      what, f.views, f.vireo_rms_px, f.omnidir_rms_px, f.pinhole_rms_px);
}

// The bar (vireo-calibrate no worse than cv::omnidir on the same corners and views), and which
// corners fit these photographs better: cornerSubPix's, by both models of the lens.
TEST(CalibrateRealImages, SameCornersCalibrateAsOpenCVDoesAndCornerSubPixFitsThisLensBetter) {
  for (const std::string side : {"left", "right"}) {
    const Figures detector = calibrate_all(real_views(side, Refinement::detector));
    const Figures subpix = calibrate_all(real_views(side, Refinement::subpix));
    print((side + ", detector's corners").c_str(), detector);
    print((side + ", + cornerSubPix").c_str(), subpix);
    ASSERT_GE(detector.views, 11) << side;
    EXPECT_EQ(detector.views, subpix.views) << side;
    EXPECT_LE(detector.vireo_rms_px, detector.omnidir_rms_px + 1e-9) << side;
    EXPECT_LE(subpix.vireo_rms_px, subpix.omnidir_rms_px + 1e-9) << side;
    // Measured: left 0.178 against 0.248 px, by either model.
    EXPECT_LT(subpix.omnidir_rms_px, 0.85 * detector.omnidir_rms_px) << side;
    EXPECT_LT(subpix.pinhole_rms_px, 0.85 * detector.pinhole_rms_px) << side;
  }
}

// The tool: by default cornerSubPix's corners, one calibration; --refine detector the detector's;
// --refine auto calibrates with both and keeps the lower RMS. The photographs are written as PNG
// (the tool reads PNG only).
TEST(CalibrateRealImages, TheToolKeepsTheCornersThatFitBetter) {
  const Figures detector = calibrate_all(real_views("left", Refinement::detector));
  const Figures subpix = calibrate_all(real_views("left", Refinement::subpix));
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "vireo-calibrate-real-images";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::string files;
  for (int i = 1; i <= 14; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "left%02d", i);
    const cv::Mat image = cv::imread(std::string(VIREO_OPENCV_DOC_DATA) + "/" + name + ".jpg");
    if (image.empty()) continue;
    const std::string png = (dir / (std::string(name) + ".png")).string();
    ASSERT_TRUE(cv::imwrite(png, image)) << png;
    files += " " + png;
  }
  const auto rms_of = [&](const std::string& refine) {
    const std::string out = run_tool("omni --board 9x6 --square 0.025 --rate-hz 15 " + refine +
                                     " -o " + (dir / "sensor.yaml").string() + files);
    const auto at = out.find("RMS reprojection error ");
    EXPECT_NE(at, std::string::npos) << out;
    return std::pair<double, std::string>(
        at == std::string::npos ? -1 : std::stod(out.substr(at + 23)), out);
  };
  const auto [standard, standard_out] = rms_of("");
  EXPECT_NEAR(standard, subpix.vireo_rms_px, 1e-4) << standard_out;
  EXPECT_EQ(standard_out.find("with the"), std::string::npos) << standard_out;
  const auto [automatic, auto_out] = rms_of("--refine auto");
  EXPECT_NEAR(automatic, subpix.vireo_rms_px, 1e-4) << auto_out;
  EXPECT_NE(auto_out.find("px (cornerSubPix)"), std::string::npos) << auto_out;
  EXPECT_NE(auto_out.find("with the detector's corners: RMS"), std::string::npos) << auto_out;
  const auto [forced, forced_out] = rms_of("--refine detector");
  EXPECT_NEAR(forced, detector.vireo_rms_px, 1e-4) << forced_out;
  EXPECT_EQ(forced_out.find("with the"), std::string::npos) << forced_out;  // one calibration
  const std::string bad_out = run_tool("omni --board 9x6 --square 0.025 --refine fancy -o " +
                                       (dir / "bad.yaml").string() + files);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.yaml"));
  EXPECT_NE(bad_out.find("--refine 'fancy': expected auto, detector or subpix"), std::string::npos)
      << bad_out;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vireo::calibrate
