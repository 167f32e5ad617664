#include "camera/pinhole.h"

#include <Eigen/Dense>

#include <cmath>

namespace vireo::camera {

Eigen::Vector2d distort(const Eigen::Vector2d& m, double k1, double k2, double p1, double p2) {
  const double x = m.x();
  const double y = m.y();
  const double r2 = x * x + y * y;
  const double radial = 1 + k1 * r2 + k2 * r2 * r2;
  return {x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x),
          y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y};
}

std::optional<Eigen::Vector2d> undistort(const Eigen::Vector2d& m_d, double k1, double k2,
                                         double p1, double p2) {
  if (k1 == 0 && k2 == 0 && p1 == 0 && p2 == 0) return m_d;
  Eigen::Vector2d m = m_d;
  for (int it = 0; it < 50; ++it) {
    const double x = m.x();
    const double y = m.y();
    const double r2 = x * x + y * y;
    const double radial = 1 + k1 * r2 + k2 * r2 * r2;
    const double dradial = k1 + 2 * k2 * r2;  // d radial / d r2
    const Eigen::Vector2d f = distort(m, k1, k2, p1, p2) - m_d;
    Eigen::Matrix2d jac;
    jac(0, 0) = radial + 2 * x * x * dradial + 2 * p1 * y + 6 * p2 * x;
    jac(0, 1) = 2 * x * y * dradial + 2 * p1 * x + 2 * p2 * y;
    jac(1, 0) = 2 * x * y * dradial + 2 * p1 * x + 2 * p2 * y;
    jac(1, 1) = radial + 2 * y * y * dradial + 6 * p1 * y + 2 * p2 * x;
    const double det = jac.determinant();
    if (!std::isfinite(det) || std::abs(det) < 1e-12) return std::nullopt;
    const Eigen::Vector2d step = jac.inverse() * f;
    m -= step;
    if (step.squaredNorm() < 1e-32 * (1 + m.squaredNorm())) break;
  }
  if (!m.allFinite() || (distort(m, k1, k2, p1, p2) - m_d).norm() > 1e-11 * (1 + m_d.norm())) {
    return std::nullopt;
  }
  return m;
}

std::optional<Eigen::Vector2d> PinholeCamera::project(const Eigen::Vector3d& p_cam) const {
  if (!(p_cam.z() > 0)) return std::nullopt;
  Eigen::Vector2d m(p_cam.x() / p_cam.z(), p_cam.y() / p_cam.z());
  if (has_distortion()) m = distort(m, k1, k2, p1, p2);
  return Eigen::Vector2d(fu * m.x() + cu, fv * m.y() + cv);
}

Eigen::Vector3d PinholeCamera::ray(const Eigen::Vector2d& px) const {
  Eigen::Vector2d m((px.x() - cu) / fu, (px.y() - cv) / fv);
  if (has_distortion()) {
    // Where Newton fails (far outside the valid range of the distortion) keep the distorted point.
    m = undistort(m, k1, k2, p1, p2).value_or(m);
  }
  return Eigen::Vector3d(m.x(), m.y(), 1.0).normalized();
}

PinholeCamera pinhole_from_fov(int width, int height, double hfov_rad) {
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fu = c.fv = (width / 2.0) / std::tan(hfov_rad / 2);
  c.cu = (width - 1) / 2.0;
  c.cv = (height - 1) / 2.0;
  return c;
}

}  // namespace vireo::camera
