#include "attitude/synthetic.h"

#include <opencv2/core.hpp>

#include <cmath>

namespace vireo::attitude::test {

cv::Mat paint_omni(const camera::OmniCamera& cam, const geometry::Mat3& world_R_camera,
                   const Painter& paint, double inner_px, double rim_px, double noise_sigma,
                   std::uint64_t seed) {
  cv::Mat img(cam.height, cam.width, CV_8UC3, cv::Scalar::all(0));
  cv::RNG rng(seed);
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) {
      const double r = std::hypot(x - cam.cu, y - cam.cv);
      if (r < inner_px || r > rim_px) continue;
      // One sample per pixel; 2x2 near the horizon (within ~3 deg), where coverage matters.
      const auto centre = cam.lift(Eigen::Vector2d(x, y));
      if (!centre) continue;
      const Eigen::Vector3d dc = (world_R_camera * *centre).normalized();
      Eigen::Vector3d acc = Eigen::Vector3d::Zero();
      if (std::abs(dc.z()) > 0.05) {
        acc = paint(dc);
      } else {
        for (int s = 0; s < 4; ++s) {
          const Eigen::Vector2d px(x - 0.25 + 0.5 * (s % 2), y - 0.25 + 0.5 * (s / 2));
          const auto d = cam.lift(px);
          if (d) acc += paint((world_R_camera * *d).normalized());
        }
        acc /= 4;
      }
      cv::Vec3b& out = img.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c)
        out[c] = cv::saturate_cast<std::uint8_t>(acc[c] + rng.gaussian(noise_sigma));
    }
  }
  return img;
}

cv::Mat ring_mask(const camera::OmniCamera& cam, double inner_px, double rim_px, int struts) {
  cv::Mat m(cam.height, cam.width, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) {
      const double dx = x - cam.cu, dy = y - cam.cv, r = std::hypot(dx, dy);
      bool ok = r >= inner_px + 2 && r <= rim_px - 2;
      for (int k = 0; k < struts && ok; ++k) {
        const double a = 2 * M_PI * (k + 0.3) / struts;
        // Distance from the strut's radial line.
        ok = std::abs(-std::sin(a) * dx + std::cos(a) * dy) > 6 ||
             std::cos(a) * dx + std::sin(a) * dy < 0;
      }
      m.at<std::uint8_t>(y, x) = ok ? 255 : 0;
    }
  }
  return m;
}

Painter scheme_painter(int scheme, double hills_rad) {
  return [scheme, hills_rad](const Eigen::Vector3d& d) -> Eigen::Vector3d {
    const double elev = std::asin(std::clamp(-d.z(), -1.0, 1.0));  // + above the horizon
    const double az = std::atan2(d.y(), d.x());
    // A skyline profile and texture periodic in azimuth (integer harmonics only).
    const double hill = hills_rad * (0.5 + 0.3 * std::sin(3 * az + 1) + 0.2 * std::sin(7 * az));
    const double tex = std::sin(5 * az + 0.3) + 0.7 * std::sin(11 * az + 2) +
                       0.5 * std::sin(23 * az + 4) + 0.4 * std::sin(37 * az + 1);
    if (elev > hill) {
      const double t = std::min(1.0, elev / 0.6);
      if (scheme == 0) return {215 - 40 * t + 6 * tex, 185 - 40 * t + 4 * tex, 160 - 50 * t};
      return {225 - 15 * t + 8 * tex, 222 - 15 * t + 8 * tex, 218 - 15 * t + 8 * tex};
    }
    // Below: the ground (darker with depression), textured in azimuth and depression.
    const double dep = -elev;
    const double rows = std::sin(40 * dep + 2 * az) + 0.5 * std::sin(90 * dep);
    if (scheme == 0)
      return {55 + 8 * tex + 6 * rows, 105 + 12 * tex + 8 * rows, 85 + 10 * tex + 6 * rows};
    return {45 + 6 * tex + 10 * rows, 70 + 8 * tex + 10 * rows, 105 + 10 * tex + 12 * rows};
  };
}

}  // namespace vireo::attitude::test
