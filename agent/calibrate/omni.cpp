#include "calibrate/omni.h"

#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/core.hpp>

#include <cmath>
#include <set>

namespace vireo::calibrate {

std::string join_names(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}

base::Result<OmniCalibration, std::string> calibrate_omni(const std::vector<View>& views,
                                                          const Board& board, cv::Size image_size,
                                                          const OmniOptions& options) {
  std::vector<std::string> names;
  for (const View& v : views) names.push_back(v.name);
  if (static_cast<int>(views.size()) < kMinOmniViews) {
    return "omni: " + std::to_string(views.size()) + " views with the board" +
           (views.empty() ? std::string() : " (" + join_names(names) + ")") + ", need at least " +
           std::to_string(kMinOmniViews);
  }
  // cv::omnidir wants CV_64FC3 / CV_64FC2 rows, one Mat per view.
  const std::vector<cv::Point3d> board_points = object_points(board);
  std::vector<cv::Mat> object, image;
  for (const View& v : views) {
    if (static_cast<int>(v.corners.size()) != board.corners()) {
      return "omni: " + v.name + ": " + std::to_string(v.corners.size()) + " corners, expected " +
             std::to_string(board.corners());
    }
    object.push_back(cv::Mat(board_points, true).reshape(3, 1));
    image.push_back(cv::Mat(v.corners, true).reshape(2, 1));
  }
  cv::Mat K, xi, D, idx;
  std::vector<cv::Mat> rvecs, tvecs;
  int flags = cv::omnidir::CALIB_FIX_SKEW;
  if (!options.estimate_distortion) {
    flags |= cv::omnidir::CALIB_FIX_K1 | cv::omnidir::CALIB_FIX_K2 | cv::omnidir::CALIB_FIX_P1 |
             cv::omnidir::CALIB_FIX_P2;
    D = cv::Mat::zeros(1, 4, CV_64F);
  }
  double rms = 0;
  try {
    rms = cv::omnidir::calibrate(
        object, image, image_size, K, xi, D, rvecs, tvecs, flags,
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 300, 1e-10), idx);
  } catch (const cv::Exception& e) {
    return "omni: cv::omnidir::calibrate failed: " + e.msg;
  }
  OmniCalibration out;
  std::set<int> used;
  for (int i = 0; i < static_cast<int>(idx.total()); ++i) used.insert(idx.at<int>(i));
  for (int i = 0; i < static_cast<int>(views.size()); ++i) {
    if (used.count(i)) {
      out.used.push_back(views[i].name);
    } else {
      out.rejected.push_back(views[i].name + ": the initialisation could not use this view");
    }
  }
  if (static_cast<int>(out.used.size()) < kMinOmniViews || K.empty() || xi.empty() ||
      !std::isfinite(rms)) {
    return "omni: calibration used " + std::to_string(out.used.size()) + " of " +
           std::to_string(views.size()) + " views, need at least " + std::to_string(kMinOmniViews);
  }
  // The RMS over every corner of the views used, recomputed here so that its definition is ours
  // (sqrt of the mean squared pixel distance), not the optimiser's internal figure.
  double sum2 = 0;
  std::size_t n = 0;
  for (int k = 0; k < static_cast<int>(idx.total()); ++k) {
    const int i = idx.at<int>(k);
    cv::Mat projected;
    cv::omnidir::projectPoints(object[i], projected, rvecs[k], tvecs[k], K, xi.at<double>(0), D);
    const cv::Mat diff = projected.reshape(2, 1) - image[i];
    sum2 += diff.dot(diff);
    n += diff.total();
  }
  rms = n ? std::sqrt(sum2 / static_cast<double>(n)) : rms;
  camera::OmniCamera& c = out.camera;
  c.width = image_size.width;
  c.height = image_size.height;
  c.xi = xi.at<double>(0);
  c.fu = K.at<double>(0, 0);
  c.fv = K.at<double>(1, 1);
  c.cu = K.at<double>(0, 2);
  c.cv = K.at<double>(1, 2);
  D = D.reshape(1, 1);
  c.k1 = D.at<double>(0);
  c.k2 = D.at<double>(1);
  c.p1 = D.at<double>(2);
  c.p2 = D.at<double>(3);
  if (options.mirror_reversed) {
    c.fv = -c.fv;
    c.p1 = -c.p1;
  }
  out.rms_px = rms;
  return out;
}

}  // namespace vireo::calibrate
