/// @file
/// Omni (catadioptric) camera calibration from checkerboard views with OpenCV contrib's
/// `cv::omnidir::calibrate` (the unified/Mei model of camera/omni.h).
///
/// The sign of fv: cv::omnidir always returns fv > 0, i.e. it describes a mirror-reversed image in
/// a y-flipped (left-handed) frame. A planar board cannot tell the two apart (flipping y is the
/// same as turning the board over), so the caller says which it is. With `mirror_reversed` (the
/// default: a single convex mirror always reverses the image) the result is given in Vireo's
/// right-handed frame, as camera::from_mirror and the simulator define it: fv < 0 and p1 negated
/// (y -> -y in Mei's distortion flips the sign of p1 only). Without it, OpenCV's numbers are
/// returned as they are (e.g. a fisheye lens described by the omni model).
#pragma once

#include <string>
#include <vector>

#include <opencv2/core/types.hpp>

#include "base/result.h"
#include "calibrate/board.h"
#include "camera/omni.h"

namespace vireo::calibrate {

/// Fewer views than this give an error: cv::omnidir's initialisation needs several board poses.
inline constexpr int kMinOmniViews = 4;

struct OmniOptions {
  bool mirror_reversed = true;      ///< see the file comment
  bool estimate_distortion = true;  ///< false: k1 = k2 = p1 = p2 = 0 (fixed)
};

struct OmniCalibration {
  camera::OmniCamera camera;          ///< in Vireo's convention (see the file comment)
  double rms_px = 0;                  ///< RMS reprojection error over the views used
  std::vector<std::string> used;      ///< view names in the final solution
  std::vector<std::string> rejected;  ///< "name: reason" for views cv::omnidir could not use
};

/// Calibrates from the views (each with its board found). Errors: too few views, or the
/// optimisation failing ("omni: 3 views with the board (a.png, b.png, c.png), need at least 4").
base::Result<OmniCalibration, std::string> calibrate_omni(const std::vector<View>& views,
                                                          const Board& board, cv::Size image_size,
                                                          const OmniOptions& options = {});

/// "a.png, b.png, c.png" (for messages).
std::string join_names(const std::vector<std::string>& names);

}  // namespace vireo::calibrate
