#include "sim/rig.h"

#include <cmath>

namespace vireo::sim {

geometry::Mat3 down_looking_R() {
  geometry::Mat3 R;
  // Columns: camera x = body y, camera y = -body x, camera z = body z.
  R << 0, -1, 0,  //
      1, 0, 0,    //
      0, 0, 1;
  return R;
}

std::vector<CameraSpec> default_rig(const RigParams& rig, const PanTiltParams& pantilt) {
  std::vector<CameraSpec> cams;

  CameraSpec omni;
  omni.name = "cam_omni";
  omni.model = CameraModel::omni;
  omni.omni = camera::paper_omni_camera(640, 480);
  omni.rate_hz = 15;
  omni.body_T_sensor = geometry::Pose::Identity();
  omni.body_T_sensor.translate(rig.omni_body_m);
  cams.push_back(omni);

  for (int side = 0; side < 2; ++side) {
    CameraSpec s;
    s.name = side == 0 ? "cam_left" : "cam_right";
    s.pinhole = camera::pinhole_from_fov(320, 240, geometry::rad(60));
    s.rate_hz = 15;
    s.body_T_sensor = geometry::Pose::Identity();
    const double y = (side == 0 ? -0.5 : 0.5) * rig.stereo_baseline_m;
    s.body_T_sensor.translate(rig.stereo_centre_body_m + geometry::Vec3(0, y, 0));
    s.body_T_sensor.rotate(down_looking_R());
    cams.push_back(s);
  }

  CameraSpec track;
  track.name = "cam_track";
  track.pinhole = camera::pinhole_from_fov(640, 480, geometry::rad(50));
  track.rate_hz = 30;
  track.on_pantilt = true;
  track.body_T_sensor = pantilt_body_T_camera(pantilt, 0, 0);
  cams.push_back(track);
  return cams;
}

}  // namespace vireo::sim
