#include "io/frame_source.h"

#include <variant>

namespace vireo::io {

geometry::Pose PanTiltMount::body_T_camera(double pan_rad, double tilt_rad) const {
  geometry::Pose T = body_T_platform;
  T.rotate(Eigen::AngleAxisd(pan_rad, geometry::Vec3::UnitZ()));
  T.rotate(Eigen::AngleAxisd(-tilt_rad, geometry::Vec3::UnitY()));
  return T * platform_T_camera;
}

camera::PinholeCamera CameraInfo::pinhole() const {
  camera::PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fu = intrinsics.at(0);
  c.fv = intrinsics.at(1);
  c.cu = intrinsics.at(2);
  c.cv = intrinsics.at(3);
  c.k1 = distortion_coefficients.at(0);
  c.k2 = distortion_coefficients.at(1);
  c.p1 = distortion_coefficients.at(2);
  c.p2 = distortion_coefficients.at(3);
  return c;
}

camera::OmniCamera CameraInfo::omni() const {
  camera::OmniCamera c;
  c.width = width;
  c.height = height;
  c.xi = intrinsics.at(0);
  c.fu = intrinsics.at(1);
  c.fv = intrinsics.at(2);
  c.cu = intrinsics.at(3);
  c.cv = intrinsics.at(4);
  c.k1 = distortion_coefficients.at(0);
  c.k2 = distortion_coefficients.at(1);
  c.p1 = distortion_coefficients.at(2);
  c.p2 = distortion_coefficients.at(3);
  return c;
}

std::int64_t stamp_ns(const Event& e) {
  return std::visit([](const auto& v) -> std::int64_t { return v.stamp_ns; }, e);
}

int camera_index(const std::vector<CameraInfo>& cameras, const std::string& name) {
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    if (cameras[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace vireo::io
