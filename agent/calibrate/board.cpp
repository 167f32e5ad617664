#include "calibrate/board.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "text/number.h"

namespace vireo::calibrate {

namespace {

bool parse_int(std::string_view s, int& out) {
  const auto v = text::parse_int(s);
  if (v) out = *v;
  return v.ok();
}

}  // namespace

base::Result<Board, std::string> parse_board(const std::string& spec, double square_m) {
  const std::string bad = "--board '" + spec + "': expected COLSxROWS (inner corners), e.g. 9x6";
  const std::size_t x = spec.find_first_of("xX");
  Board b;
  if (x == std::string::npos) return bad;
  const std::string_view s(spec);
  if (!parse_int(s.substr(0, x), b.cols) || !parse_int(s.substr(x + 1), b.rows)) return bad;
  if (b.cols < 2 || b.rows < 2) {
    return "--board '" + spec + "': need at least 2x2 inner corners";
  }
  if (!(square_m > 0) || !std::isfinite(square_m)) {
    return std::string("--square: the side of a square must be a positive number of metres");
  }
  b.square_m = square_m;
  return b;
}

std::vector<cv::Point3d> object_points(const Board& board) {
  std::vector<cv::Point3d> p;
  p.reserve(board.corners());
  for (int j = 0; j < board.rows; ++j) {
    for (int i = 0; i < board.cols; ++i) p.emplace_back(i * board.square_m, j * board.square_m, 0);
  }
  return p;
}

base::Result<cv::Mat, std::string> grey_of(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  if (image.channels() != 3) return std::string("expected a grey or BGR image");
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

base::Result<std::vector<cv::Point2d>, std::string> find_board(const cv::Mat& image,
                                                               const Board& board,
                                                               Refinement refinement) {
  const std::string size = std::to_string(board.cols) + "x" + std::to_string(board.rows);
  if (image.empty()) return std::string("empty image");
  auto grey_or = grey_of(image);
  if (!grey_or.ok()) return grey_or.error();
  const cv::Mat& grey = grey_or.value();
  const cv::Size pattern(board.cols, board.rows);
  std::vector<cv::Point2f> c;
  // The sector-based detector: it copes with the strong, non-uniform scale of omni images where
  // the classic one fails (and can take seconds doing so). Its CALIB_CB_ACCURACY mode is 4x
  // slower for no better corners than cornerSubPix gives after it (tests/calibrate measured
  // 0.06-0.11 px RMS against truth either way).
  if (!cv::findChessboardCornersSB(grey, pattern, c, 0) ||
      static_cast<int>(c.size()) != board.corners()) {
    return "board " + size + " not found";
  }
  std::vector<cv::Point2d> out(c.begin(), c.end());
  if (refinement == Refinement::subpix) out = refine_corners(grey, board, out);
  return out;
}

std::vector<cv::Point2d> refine_corners(const cv::Mat& image, const Board& board,
                                        const std::vector<cv::Point2d>& corners) {
  std::vector<cv::Point2f> c(corners.begin(), corners.end());
  auto grey = grey_of(image);
  if (!grey.ok() || static_cast<int>(c.size()) != board.corners()) return corners;
  double spacing = 1e9;
  for (int j = 0; j < board.rows; ++j) {
    for (int i = 0; i + 1 < board.cols; ++i) {
      spacing = std::min(spacing, cv::norm(c[j * board.cols + i + 1] - c[j * board.cols + i]));
    }
  }
  for (int j = 0; j + 1 < board.rows; ++j) {
    for (int i = 0; i < board.cols; ++i) {
      spacing = std::min(spacing, cv::norm(c[(j + 1) * board.cols + i] - c[j * board.cols + i]));
    }
  }
  const int win = std::clamp(static_cast<int>(spacing / 3), 2, 11);
  cv::cornerSubPix(grey.value(), c, cv::Size(win, win), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-3));
  return std::vector<cv::Point2d>(c.begin(), c.end());
}

}  // namespace vireo::calibrate
