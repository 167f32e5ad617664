#include "runtime/servo_geometry.h"

#include <algorithm>
#include <cmath>

namespace vireo::runtime {

base::Result<control::ServoConfig, std::string> servo_config(const sensor::CameraInfo& camera) {
  const std::string who = camera.name + ": ";
  if (!camera.pantilt) {
    return who +
           "no pantilt: block in its sensor.yaml (pan_range_rad, tilt_range_rad; "
           "docs/datasets.md), so no platform to servo";
  }
  if (camera.model != sensor::CameraInfo::Model::pinhole || camera.intrinsics.size() != 4) {
    return who + "servoing needs a pinhole camera's focal lengths (fu, fv)";
  }
  const double fu = camera.intrinsics[0], fv = camera.intrinsics[1];
  if (!(std::isfinite(fu) && fu > 0 && std::isfinite(fv) && fv > 0)) {
    return who + "focal lengths must be positive";
  }
  if (camera.width <= 0 || camera.height <= 0) return who + "no resolution";
  const sensor::PanTiltMount& m = *camera.pantilt;
  auto bad = [](double lo, double hi) {
    return !(std::isfinite(lo) && std::isfinite(hi) && hi > lo);
  };
  if (bad(m.pan_min_rad, m.pan_max_rad)) {
    return who + "pantilt: pan_range_rad must be [min, max] with min < max";
  }
  if (bad(m.tilt_min_rad, m.tilt_max_rad)) {
    return who + "pantilt: tilt_range_rad must be [min, max] with min < max";
  }
  control::ServoConfig c;
  c.image_width_px = camera.width;
  c.image_height_px = camera.height;
  c.pan_min_cmd = c.tilt_min_cmd = 0;
  c.pan_max_cmd = c.tilt_max_cmd = sensor::PanTiltMount::kMaxCmd;
  c.pan_rad_per_cnt = m.pan_rad_per_cmd();
  c.tilt_rad_per_cnt = m.tilt_rad_per_cmd();
  c.tilt_min_rad = m.tilt_min_rad;
  c.pan_px_per_cnt = fu * c.pan_rad_per_cnt;
  c.tilt_px_per_cnt = fv * c.tilt_rad_per_cnt;
  c.pan_ahead_cmd = std::clamp(-m.pan_min_rad / c.pan_rad_per_cnt, c.pan_min_cmd, c.pan_max_cmd);
  c.heading_enabled = false;
  return c;
}

}  // namespace vireo::runtime
