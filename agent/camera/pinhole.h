/// @file
/// Pinhole camera with radial-tangential distortion, as OpenCV and Kalibr (`pinhole`,
/// `radial-tangential`) define it.
///
/// Camera frame (OpenCV convention): z along the optical axis (into the scene), x right, y down in
/// the image. Pixel coordinates: (0, 0) is the centre of the top-left pixel, u to the right, v
/// down.
#pragma once

#include <Eigen/Core>

#include <optional>

namespace vireo::camera {

struct PinholeCamera {
  int width = 0;                          ///< image width, pixels
  int height = 0;                         ///< image height, pixels
  double fu = 0;                          ///< focal length along u, pixels
  double fv = 0;                          ///< focal length along v, pixels
  double cu = 0;                          ///< principal point u, pixels
  double cv = 0;                          ///< principal point v, pixels
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0;  ///< radial-tangential distortion (OpenCV order)

  bool has_distortion() const { return k1 != 0 || k2 != 0 || p1 != 0 || p2 != 0; }

  /// The pixel where the camera-frame point `p_cam` is imaged, or nullopt when it is not in front
  /// of the camera (z <= 0). The pixel may lie outside the image: check with `contains`.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_cam) const;

  /// The unit ray (camera frame, z > 0) through pixel `px`. With distortion set, the distortion is
  /// inverted iteratively (Newton) to ~1e-15 on the normalised plane. Precondition: fu, fv != 0.
  Eigen::Vector3d ray(const Eigen::Vector2d& px) const;

  /// True when `px` lies inside the image (pixel centres 0..width-1 with half a pixel margin).
  bool contains(const Eigen::Vector2d& px) const {
    return px.x() >= -0.5 && px.y() >= -0.5 && px.x() < width - 0.5 && px.y() < height - 0.5;
  }
};

/// Radial-tangential distortion of a normalised-plane point (x, y): OpenCV's and Mei's form
///   x_d = x (1 + k1 r^2 + k2 r^4) + 2 p1 x y + p2 (r^2 + 2 x^2)
///   y_d = y (1 + k1 r^2 + k2 r^4) + p1 (r^2 + 2 y^2) + 2 p2 x y
Eigen::Vector2d distort(const Eigen::Vector2d& m, double k1, double k2, double p1, double p2);

/// The inverse of `distort` by Newton's method from the distorted point; nullopt when it does not
/// converge (distortion not invertible there).
std::optional<Eigen::Vector2d> undistort(const Eigen::Vector2d& m_d, double k1, double k2,
                                         double p1, double p2);

/// A camera with square pixels, the principal point at the image centre and a horizontal field
/// of view: the simulator's cameras, and the guess for an uncalibrated video.
PinholeCamera pinhole_from_fov(int width, int height, double hfov_rad);

}  // namespace vireo::camera
