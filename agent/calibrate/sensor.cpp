#include "calibrate/sensor.h"

#include <cmath>
#include <sstream>

#include "io/dataset.h"
#include "text/number.h"

namespace vireo::calibrate {

namespace {

// What every calibrated camera's sensor.yaml shares: size, rate, pose and comment.
template <class Camera>
sensor::CameraInfo camera_info(const Camera& c, const SensorExtras& extras) {
  sensor::CameraInfo info;
  info.width = c.width;
  info.height = c.height;
  info.rate_hz = extras.rate_hz;
  info.body_T_sensor = extras.body_T_sensor;
  info.distortion_coefficients = {c.k1, c.k2, c.p1, c.p2};
  info.comment = extras.comment;
  return info;
}

}  // namespace

sensor::CameraInfo omni_camera_info(const camera::OmniCamera& c, const SensorExtras& extras) {
  sensor::CameraInfo info = camera_info(c, extras);
  info.name = "cam_omni";
  info.model = sensor::CameraInfo::Model::omni;
  info.intrinsics = {c.xi, c.fu, c.fv, c.cu, c.cv};
  return info;
}

sensor::CameraInfo pinhole_camera_info(const camera::PinholeCamera& c, const SensorExtras& extras) {
  sensor::CameraInfo info = camera_info(c, extras);
  info.name = "cam";
  info.model = sensor::CameraInfo::Model::pinhole;
  info.intrinsics = {c.fu, c.fv, c.cu, c.cv};
  return info;
}

std::string sensor_yaml_text(const sensor::CameraInfo& camera) {
  const std::string text = io::sensor_yaml(camera);
  if (camera.rate_hz > 0) return text;
  std::istringstream in(text);
  std::string out, line;
  while (std::getline(in, line)) {
    if (line.rfind("rate_hz:", 0) == 0) continue;
    out += line + "\n";
  }
  return out;
}

base::Result<geometry::Pose, std::string> parse_pose(const std::string& text,
                                                     const std::string& option) {
  const auto numbers = vireo::text::parse_doubles(text);
  if (!numbers) {
    return option + " '" + text + "': expected 16 numbers (4x4 row-major) or 3 (x,y,z metres)";
  }
  const std::vector<double>& v = *numbers;
  geometry::Pose T = geometry::Pose::Identity();
  if (v.size() == 3) {
    T.translation() = geometry::Vec3(v[0], v[1], v[2]);
    return T;
  }
  if (v.size() != 16) {
    return option + ": expected 16 numbers (4x4 row-major) or 3 (x,y,z metres), got " +
           std::to_string(v.size());
  }
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) M(r, c) = v[4 * r + c];
  }
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      R.determinant() < 0 || M.row(3).cwiseAbs().head<3>().maxCoeff() > 1e-9 ||
      std::abs(M(3, 3) - 1) > 1e-9) {
    return option +
           ": not a rigid transform (rotation orthonormal with determinant +1, last row "
           "0, 0, 0, 1)";
  }
  T.matrix() = M;
  return T;
}

}  // namespace vireo::calibrate
