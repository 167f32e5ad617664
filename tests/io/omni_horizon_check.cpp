#include "io/omni_horizon_check.h"

#include <yaml-cpp/yaml.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace vireo::io::check {

namespace fs = std::filesystem;

namespace {

struct Truth {
  long long t;
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
};

std::vector<std::vector<std::string>> csv(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string c;
    while (std::getline(s, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

// Bilinear sample of a BGR image; false outside.
bool sample(const cv::Mat& img, double x, double y, cv::Vec3d& out) {
  if (x < 0 || y < 0 || x > img.cols - 1.001 || y > img.rows - 1.001) return false;
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const double fx = x - x0, fy = y - y0;
  cv::Vec3d a = img.at<cv::Vec3b>(y0, x0), b = img.at<cv::Vec3b>(y0, x0 + 1);
  cv::Vec3d c = img.at<cv::Vec3b>(y0 + 1, x0), d = img.at<cv::Vec3b>(y0 + 1, x0 + 1);
  out = (a * (1 - fx) + b * fx) * (1 - fy) + (c * (1 - fx) + d * fx) * fy;
  return true;
}

}  // namespace

HorizonReport check_omni_horizon(const fs::path& dir, const HorizonOptions& o) {
  HorizonReport rep;
  const fs::path cam = dir / "mav0" / o.camera;
  YAML::Node y;
  try {
    y = YAML::LoadFile((cam / "sensor.yaml").string());
  } catch (const std::exception& e) {
    rep.error = (cam / "sensor.yaml").string() + ": " + e.what();
    return rep;
  }
  if (y["camera_model"].as<std::string>() != "omni") {
    rep.error = "not an omni camera";
    return rep;
  }
  const auto intr = y["intrinsics"].as<std::vector<double>>();
  const auto dist = y["distortion_coefficients"].as<std::vector<double>>();
  const auto tbs = y["T_BS"]["data"].as<std::vector<double>>();
  Eigen::Matrix4d T_BS;
  for (int i = 0; i < 16; ++i) T_BS(i / 4, i % 4) = tbs[i];
  const double xi = intr[0];
  const cv::Matx33d K(intr[1], 0, intr[3], 0, intr[2], intr[4], 0, 0, 1);
  const cv::Vec4d D(dist[0], dist[1], dist[2], dist[3]);
  const cv::Point2d centre(intr[3], intr[4]);
  cv::Mat mask;
  if (y["mask"])
    mask = cv::imread((cam / y["mask"].as<std::string>()).string(), cv::IMREAD_GRAYSCALE);

  std::vector<Truth> truth;
  for (const auto& r : csv(dir / "mav0/state_groundtruth_estimate0/data.csv")) {
    truth.push_back(
        {std::stoll(r[0]),
         {std::stod(r[1]), std::stod(r[2]), std::stod(r[3])},
         Eigen::Quaterniond(std::stod(r[4]), std::stod(r[5]), std::stod(r[6]), std::stod(r[7]))});
  }
  if (truth.size() < 2) {
    rep.error = "no ground truth";
    return rep;
  }
  const auto frames = csv(cam / "data.csv");
  std::vector<double> spreads, ranges, medians;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    if (o.max_frames > 0 && static_cast<int>(k) >= o.max_frames) break;
    const long long t = std::stoll(frames[k][0]);
    // Truth at the frame's stamp: slerp between the bracketing rows.
    auto it = std::lower_bound(truth.begin(), truth.end(), t,
                               [](const Truth& a, long long v) { return a.t < v; });
    if (it == truth.end()) continue;
    Eigen::Vector3d p = it->p;
    Eigen::Quaterniond q = it->q;
    if (it->t != t && it != truth.begin()) {
      const Truth& a = *(it - 1);
      const double f = static_cast<double>(t - a.t) / static_cast<double>(it->t - a.t);
      p = a.p + f * (it->p - a.p);
      q = a.q.slerp(f, it->q);
    }
    Eigen::Matrix4d W_B = Eigen::Matrix4d::Identity();
    W_B.topLeftCorner<3, 3>() = q.normalized().toRotationMatrix();
    W_B.topRightCorner<3, 1>() = p;
    const Eigen::Matrix4d W_C = W_B * T_BS;
    const Eigen::Matrix3d R_cw = W_C.topLeftCorner<3, 3>().transpose();
    const Eigen::Vector3d c = W_C.topRightCorner<3, 1>();
    const Eigen::Vector3d t_cw = -R_cw * c;
    // The true horizon of the ground plane: level directions from the camera, very far away.
    std::vector<cv::Point3d> world;
    for (double a = 0; a < 360; a += o.azimuth_step_deg) {
      const double r = a * M_PI / 180;
      world.emplace_back(c.x() + 1e7 * std::cos(r), c.y() + 1e7 * std::sin(r), c.z());
    }
    cv::Mat R_cv(3, 3, CV_64F), rvec,
        tvec = (cv::Mat_<double>(3, 1) << t_cw.x(), t_cw.y(), t_cw.z());
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) R_cv.at<double>(i, j) = R_cw(i, j);
    }
    cv::Rodrigues(R_cv, rvec);
    std::vector<cv::Point2d> pix;
    cv::omnidir::projectPoints(world, pix, rvec, tvec, K, xi, D);

    const cv::Mat img = cv::imread((cam / "data" / frames[k][1]).string(), cv::IMREAD_COLOR);
    if (img.empty()) continue;
    std::vector<double> offsets;
    for (const cv::Point2d& h : pix) {
      const cv::Point2d d = h - centre;
      const double r0 = std::hypot(d.x, d.y);
      if (r0 < 1) continue;
      const cv::Point2d u = d / r0;
      // Profile of the sky weighting 3B^2/(R+G+B) (the paper's), 0.25 px steps.
      const double step = 0.25;
      const int n = static_cast<int>(2 * o.search_px / step) + 1;
      std::vector<double> f(n);
      bool ok = true;
      for (int i = 0; i < n && ok; ++i) {
        const double r = r0 - o.search_px + i * step;
        const double x = centre.x + r * u.x, yy = centre.y + r * u.y;
        // Averaged across a 2 px wide band (5 samples tangentially) against the sensor noise.
        cv::Vec3d bgr(0, 0, 0);
        for (int j = -2; j <= 2 && ok; ++j) {
          cv::Vec3d b;
          ok = sample(img, x - 0.5 * j * u.y, yy + 0.5 * j * u.x, b);
          bgr += b / 5.0;
        }
        if (ok && !mask.empty()) {
          const int mx = static_cast<int>(std::lround(x)), my = static_cast<int>(std::lround(yy));
          ok = mx >= 0 && my >= 0 && mx < mask.cols && my < mask.rows &&
               mask.at<std::uint8_t>(my, mx) != 0;
        }
        if (ok) f[i] = 3 * bgr[0] * bgr[0] / std::max(1.0, bgr[0] + bgr[1] + bgr[2]);
      }
      if (!ok) continue;
      // Derivative of the 1 px-smoothed profile; the skyline is its largest rise outward
      // (ground inside the ring, sky outside).
      std::vector<double> g(n, 0);
      for (int i = 0; i < n; ++i) {
        double s = 0, w = 0;
        for (int j = -8; j <= 8; ++j) {
          const int k2 = std::clamp(i + j, 0, n - 1);
          const double wj = std::exp(-0.5 * (j * step) * (j * step));
          s += wj * f[k2];
          w += wj;
        }
        g[i] = s / w;
      }
      int best = -1;
      double best_d = 0;
      for (int i = 1; i + 1 < n; ++i) {
        const double dd = g[i + 1] - g[i - 1];
        if (dd > best_d) {
          best_d = dd;
          best = i;
        }
      }
      if (best <= 1 || best >= n - 2 || best_d < 2.0) continue;
      const double ym = g[best] - g[best - 2], y0 = g[best + 1] - g[best - 1],
                   yp = g[best + 2] - g[best];
      const double den = ym - 2 * y0 + yp;
      const double sub = den < 0 ? 0.5 * (ym - yp) / den : 0;
      offsets.push_back(-o.search_px + (best + std::clamp(sub, -1.0, 1.0)) * step);
    }
    if (offsets.size() < 20) continue;
    FrameResult fr;
    fr.stamp_ns = t;
    fr.lines = static_cast<int>(offsets.size());
    fr.median_px = percentile(offsets, 0.5);
    fr.spread_px = percentile(offsets, 0.95) - percentile(offsets, 0.05);
    fr.range_px = *std::max_element(offsets.begin(), offsets.end()) -
                  *std::min_element(offsets.begin(), offsets.end());
    rep.frames.push_back(fr);
    spreads.push_back(fr.spread_px);
    ranges.push_back(fr.range_px);
    medians.push_back(fr.median_px);
  }
  if (rep.frames.empty()) {
    rep.error = "no frame could be measured";
    return rep;
  }
  rep.max_spread_px = *std::max_element(spreads.begin(), spreads.end());
  rep.median_spread_px = percentile(spreads, 0.5);
  rep.p95_spread_px = percentile(spreads, 0.95);
  rep.max_range_px = *std::max_element(ranges.begin(), ranges.end());
  rep.median_offset_px = percentile(medians, 0.5);
  return rep;
}

}  // namespace vireo::io::check
