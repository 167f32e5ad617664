/// @file
/// POV-Ray scenes for Vireo's cameras: a third-party renderer (POV-Ray 3.7) draws the world at the
/// poses of a dataset, so the estimators can be measured on images that our own renderer
/// (agent/render) did not make. Pure text generation and geometry: no files, no processes.
///
/// Frames. World NED, body FRD, camera frames as agent/camera defines them. POV-Ray's frame is
/// left-handed, y up; Vireo maps NED (n, e, d) to POV (x, y, z) = (e, -d, n), a reflection
/// (det -1). Every camera is given to POV-Ray as explicit location/direction/right/up vectors
/// (never look_at or sky, which are the only places POV-Ray's handedness enters), so the reflection
/// of the labels does not mirror the picture: a pixel's ray is direction + x right + y up, whatever
/// the handedness.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "geometry/frames.h"
#include "sensor/frame_source.h"

namespace vireo::povray {

/// NED coordinates to POV-Ray's: (n, e, d) -> (e, -d, n).
geometry::Vec3 pov_from_ned(const geometry::Vec3& ned);

/// A POV-Ray camera statement's vectors, in POV coordinates.
struct PovCamera {
  bool orthographic = false;
  geometry::Vec3 location, direction, right, up;
};

/// What one frame needs: the camera statement, the transform the world is drawn with, and the
/// objects that travel with the camera (the mirror).
struct PovView {
  PovCamera camera;
  /// A POV `transform { ... }` applied to every world object (declared as WorldTransform before
  /// world.inc is included); identity when empty.
  std::string world_transform;
  /// Its rotation alone, for the sky (a sky_sphere is at infinity: a translation would shift its
  /// pattern, not the view).
  std::string world_rotation;
  /// Scene switches declared before world.inc (the detail weights, see world_inc).
  std::string declarations;
  std::string objects;
};

/// The physical catadioptric camera: a paraboloidal mirror (focus at the camera frame's origin,
/// axis = camera z, the mirror's apex at z = +h/2 facing the camera) seen by an orthographic camera
/// looking along -z from below. A world ray aimed at the focus meets the mirror at
/// h (dx, dy, dz)/(1 + dz) and goes on parallel to the axis, so the image is the unified model with
/// xi = 1 and |fu| = |fv| = h * pixels-per-metre of the orthographic camera.
struct ParabolicOmni {
  int width = 640, height = 480;
  double fu_px = 152.0;   ///< > 0: +x of the camera frame to the right of the image
  double fv_px = -152.0;  ///< < 0: the mirror's reflection (+y of the camera frame up)
  double cu_px = 322.0;   ///< the mirror axis' pixel; off-centre like a real assembly
  double cv_px = 237.5;
  double mirror_h_m = 0.05;       ///< paraboloid parameter: focus to apex is h/2
  double rim_radius_px = 236.0;   ///< the mirror's rim (in the image): 25 deg above the horizon
  double inner_radius_px = 42.0;  ///< inside: the camera's own reflection (30 deg from the nadir)
  double reflectance = 0.9;

  sensor::CameraInfo camera_info(const geometry::Pose& body_T_sensor, double rate_hz) const;
  /// 255 between the inner radius and 2 px inside the rim, 0 elsewhere.
  cv::Mat mask() const;
  /// The orthographic camera for the mirror at world_T_camera (NED). The vectors do not depend on
  /// the output resolution: rendered at S times width and height and averaged over S x S blocks,
  /// the pixel centres stay where the intrinsics say (see pov_scene.cpp).
  PovCamera pov_camera(const geometry::Pose& world_T_camera) const;
  /// The mirror, its mount and the camera body below it, as POV-Ray objects at world_T_camera.
  std::string objects(const geometry::Pose& world_T_camera) const;
  /// The frame at world_T_camera. POV-Ray 3.7's quadric solver loses a paraboloid whose axis is
  /// not exactly along a coordinate axis (rays parallel to the axis give a leading coefficient
  /// of ~1e-17 instead of 0, and the quadratic formula then fails), so the camera and mirror stay
  /// at the camera frame = NED pose (axis exactly along POV -y) and the world is moved instead, by
  /// camera_T_world (a proper rotation in POV coordinates).
  PovView view(const geometry::Pose& world_T_camera) const;
};

/// A perspective camera (no distortion): the stereo pair.
struct PovPinhole {
  int width = 320, height = 240;
  double fu_px = 0, fv_px = 0, cu_px = 0, cv_px = 0;

  /// Square pixels, principal point at the image centre, horizontal field of view `hfov_rad`
  /// (what POV-Ray's `angle` states): f = (width / 2) / tan(hfov / 2).
  static PovPinhole from_hfov(int width, int height, double hfov_rad);
  sensor::CameraInfo camera_info(const std::string& name, const geometry::Pose& body_T_sensor,
                                 double rate_hz) const;
  /// As ParabolicOmni::pov_camera: independent of the output resolution.
  PovCamera pov_camera(const geometry::Pose& world_T_camera) const;
  /// The frame at world_T_camera (the world untransformed), rendered with `supersample` x
  /// `supersample` rays a pixel (sets the ground's detail weights, see world_inc).
  PovView view(const geometry::Pose& world_T_camera, int supersample) const;
};

/// Where the world's texture files are (copied into the render directory: POV-Ray's default
/// I/O restrictions only read there).
struct WorldAssets {
  std::string aerial_large = "aero1.png";  ///< tiles the ground every 420 m, and every 2.4 m
  std::string aerial_small = "aero3.png";  ///< tiles it every 24 m and every 8 m, rotated
};

/// The world shared by every camera: flat ground at down = 0 textured with real aerial photographs
/// and POV-Ray procedural fine texture, a procedural sky with clouds, the sun, hills and tree lines
/// 0.9-2.5 km away (a skyline up to ~1.2 deg above the horizon, not a circle). Text of an .inc
/// file.
/// The finer ground layers (photographs every 24, 8 and 2.4 m, the gravel) fade out by the weights
/// Detail24, Detail8, Detail2 and DetailGravel (1 = full detail), which each view declares from
/// the spacing of its ray samples on the ground (detail_declarations): POV-Ray samples a pixel at
/// points and has no mip-mapping.
std::string world_inc(const WorldAssets& assets);

/// The detail weights' declarations for rays `sample_spacing_m` apart on the ground.
std::string detail_declarations(double sample_spacing_m);

/// A scene that renders one frame per POV-Ray animation frame (frame_number 0..N-1), each from
/// its view, over the world of `world_inc_file`.
std::string animation_pov(const std::vector<PovView>& views, const std::string& world_inc_file);

/// world_T_body at `stamp_ns` from a state stream (sorted by stamp, non-empty): position
/// interpolated linearly, attitude by slerp, clamped to the stream's ends.
geometry::Pose world_T_body_at(const std::vector<sensor::TruthSample>& truth,
                               std::int64_t stamp_ns);

/// A POV vector literal "<x, y, z>" with full precision.
std::string pov_vector(const geometry::Vec3& v);

}  // namespace vireo::povray
