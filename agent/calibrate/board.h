/// @file
/// Checkerboard targets: the `COLSxROWS` spec (inner corners, as OpenCV counts them), their
/// object points and finding them in an image (cv::findChessboardCornersSB, OpenCV 4's
/// sector-based detector, optionally followed by cornerSubPix).
///
/// Board frame: origin at the first inner corner the detector reports, x along a row of corners,
/// y from row to row, z = x cross y; points (i s, j s, 0) in the detector's order (row by row).
/// Which corner comes first is the detector's choice (a board with an odd number of squares both
/// ways looks the same turned by 180 degrees): single-camera calibration does not care, stereo
/// pairs are matched in calibrate_stereo.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include "base/result.h"

namespace vireo::calibrate {

struct Board {
  int cols = 0;         ///< inner corners along a row
  int rows = 0;         ///< inner corners along a column
  double square_m = 0;  ///< side of a square, metres

  int corners() const { return cols * rows; }
};

/// "COLSxROWS" (e.g. "9x6", inner corners, each >= 2) and the square side (> 0 m); the error
/// says what was wrong: "--board '9-6': expected COLSxROWS (inner corners), e.g. 9x6".
base::Result<Board, std::string> parse_board(const std::string& spec, double square_m);

/// A calibration image as grey: CV_8UC1 as it is (shared), CV_8UC3 (BGR) converted; anything
/// else: "expected a grey or BGR image".
base::Result<cv::Mat, std::string> grey_of(const cv::Mat& image);

/// The corners in the board frame, metres, in findChessboardCorners' order.
std::vector<cv::Point3d> object_points(const Board& board);

/// Which sub-pixel corners a view keeps (`vireo-calibrate --refine`, docs/calibration.md). The
/// default is subpix: on OpenCV's own photographs of a 9x6 board it fits 0.18 px RMS against the
/// detector's 0.25 px, and on rendered boards it recovers the camera 5x closer to the truth
/// (worst pixel 0.34 against 1.7 px) at about the same RMS. On a real parabolic-mirror set
/// (issue 13) the detector's corners fitted better (0.36 against 0.47 px), so both are offered.
enum class Refinement {
  detector,  ///< cv::findChessboardCornersSB's own sub-pixel corners, as they are
  subpix,    ///< then cv::cornerSubPix (refine_corners)
};

/// An image's board corners (pixels, (0, 0) = centre of the top-left pixel) at sub-pixel
/// precision, or the reason they are not there ("board 9x6 not found").
/// `image`: CV_8UC1 or CV_8UC3 (BGR).
base::Result<std::vector<cv::Point2d>, std::string> find_board(
    const cv::Mat& image, const Board& board, Refinement refinement = Refinement::subpix);

/// The detector's `corners` of `board` refined by cv::cornerSubPix in a window of a third of the
/// closest corner spacing (so that it stays inside a square). `image`: CV_8UC1 or CV_8UC3.
std::vector<cv::Point2d> refine_corners(const cv::Mat& image, const Board& board,
                                        const std::vector<cv::Point2d>& corners);

/// An image (named by its file) with the board found in it.
struct View {
  std::string name;
  std::vector<cv::Point2d> corners;
};

}  // namespace vireo::calibrate
