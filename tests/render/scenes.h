/// @file
/// Cameras and poses shared by the render tests, the doc images and the render benchmark.
#pragma once

#include "camera/omni.h"
#include "camera/pinhole.h"
#include "geometry/frames.h"
#include "render/omni_renderer.h"

namespace vireo::render::testing {

/// The down-looking stereo cameras: 320x240, ~60 degrees horizontal field of view.
inline camera::PinholeCamera stereo_camera() {
  return {320, 240, 277.0, 277.0, 159.5, 119.5};
}
/// The pan-tilt tracking camera: 640x480, ~49 degrees horizontal.
inline camera::PinholeCamera tracking_camera() {
  return {640, 480, 700.0, 700.0, 319.5, 239.5};
}
inline camera::OmniCamera omni_camera() {
  return camera::paper_omni_camera(640, 480);
}
inline OmniRig omni_rig() {
  return OmniRig{};
}

/// body_R_camera of a camera looking straight down, image top towards the nose.
inline geometry::Mat3 body_R_down_camera() {
  geometry::Mat3 r;
  r.col(0) = geometry::Vec3(0, 1, 0);   // image right = body right
  r.col(1) = geometry::Vec3(-1, 0, 0);  // image down = body backwards
  r.col(2) = geometry::Vec3(0, 0, 1);   // optical axis = body down
  return r;
}

/// body_R_camera of a camera looking forward, tilted down by `tilt_rad`, image up = body up.
inline geometry::Mat3 body_R_forward_camera(double tilt_rad) {
  geometry::Mat3 fwd;
  fwd.col(0) = geometry::Vec3(0, 1, 0);  // x right
  fwd.col(1) = geometry::Vec3(0, 0, 1);  // y down
  fwd.col(2) = geometry::Vec3(1, 0, 0);  // z forward
  return Eigen::AngleAxisd(tilt_rad, geometry::Vec3::UnitY()).toRotationMatrix().transpose() * fwd;
}

inline geometry::Pose pose(const geometry::Vec3& world_p_m, const geometry::EulerZyx& e,
                           const geometry::Mat3& body_R_camera = geometry::Mat3::Identity(),
                           const geometry::Vec3& body_p_camera = geometry::Vec3::Zero()) {
  geometry::Pose world_T_body = geometry::Pose::Identity();
  world_T_body.linear() = geometry::rotation_from_euler(e);
  world_T_body.translation() = world_p_m;
  geometry::Pose body_T_camera = geometry::Pose::Identity();
  body_T_camera.linear() = body_R_camera;
  body_T_camera.translation() = body_p_camera;
  return world_T_body * body_T_camera;
}

}  // namespace vireo::render::testing
