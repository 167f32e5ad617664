// Real images: the Middlebury 2006 "Aloe" pair shipped by Debian's opencv-doc
// (/usr/share/doc/opencv-doc/examples/data/aloeL.jpg, aloeR.jpg, aloeGT.png). The files are
// 1282 x 1110 (Middlebury's full size) and aloeGT.png holds the disparity in pixels at that size
// (checked: values 0 = unknown, else ~ 45..255 = the disparities at 1282 px width; our matches
// agree with the values as they are and not with them scaled by 1/2 or 2, see below). Of the
// corners that survive the double check, >= 95 % must be within 1 px of the ground truth.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>

#include "stereo/height.h"
#include "stereo/match.h"
#include "stereo/zncc.h"

namespace vireo::stereo {
namespace {

const std::string kDir = "/usr/share/doc/opencv-doc/examples/data/";

struct Aloe {
  cv::Mat left, right, gt;
};

std::optional<Aloe> load() {
  Aloe a;
  a.left = cv::imread(kDir + "aloeL.jpg", cv::IMREAD_GRAYSCALE);
  a.right = cv::imread(kDir + "aloeR.jpg", cv::IMREAD_GRAYSCALE);
  a.gt = cv::imread(kDir + "aloeGT.png", cv::IMREAD_UNCHANGED);
  if (a.left.empty() || a.right.empty() || a.gt.empty()) return std::nullopt;
  return a;
}

/// Fractions of double-checked matches within 1 px of gt * scale (matches with known gt).
struct Score {
  int matched = 0, known = 0, within = 0;
  double fraction() const { return known ? static_cast<double>(within) / known : 0; }
};

Score score(const Aloe& a, const std::vector<StereoMatch>& matches, double scale) {
  Score s;
  s.matched = static_cast<int>(matches.size());
  for (const auto& m : matches) {
    const int g = a.gt.at<unsigned char>(cvRound(m.v_px), cvRound(m.u_px));
    if (g == 0) continue;  // unknown
    ++s.known;
    s.within += std::abs(m.disparity_px - g * scale) <= 1.0;
  }
  return s;
}

TEST(StereoAloe, DoubleCheckedCornersMatchTheGroundTruth) {
  const auto a = load();
  if (!a) GTEST_SKIP() << "opencv-doc not installed (" << kDir << ")";
  ASSERT_EQ(a->left.size(), a->gt.size());
  ASSERT_EQ(a->gt.type(), CV_8UC1);
  double lo, hi;
  cv::minMaxLoc(a->gt, &lo, &hi, nullptr, nullptr, a->gt > 0);
  EXPECT_GT(hi, 200);  // disparities at full size: up to a fifth of the 1282 px width
  EXPECT_LT(lo, 60);
  std::cout << "ground truth disparities " << lo << " .. " << hi << " px\n";

  CornerConfig cc;  // the defaults (9 x 9 patches, ZNCC >= 0.8), more corners for 1.4 Mpx
  cc.max_corners = 4000;
  cc.cell_px = 6;
  CornerScratch cs;
  Features fl, fr;
  detect_features(a->left, cc, fl, cs);
  detect_features(a->right, cc, fr, cs);
  MatchConfig mc;
  mc.min_disparity_px = 20;  // the scene's range (the background is at ~45 px)
  mc.max_disparity_px = 240;
  mc.unique_margin = 0;  // no better score anywhere else on the row
  MatchScratch ms;
  std::vector<StereoMatch> matches;
  match_stereo(fl, fr, a->left, a->right, mc, cc.min_patch_sigma, ms, matches);
  const Score s = score(*a, matches, 1.0);
  std::cout << fl.size() << " / " << fr.size() << " corners, " << s.matched << " double-checked, "
            << s.known << " with ground truth, " << s.within << " within 1 px ("
            << 100 * s.fraction() << " %)\n";
  EXPECT_GT(s.known, 1000);
  EXPECT_GE(s.fraction(), 0.95);
  // The scale of aloeGT.png is 1 (px of these images): other scales do not fit.
  EXPECT_LT(score(*a, matches, 0.5).fraction(), 0.2);
  EXPECT_LT(score(*a, matches, 2.0).fraction(), 0.2);
}

}  // namespace
}  // namespace vireo::stereo
