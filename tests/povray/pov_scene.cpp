#include "povray/pov_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <opencv2/imgproc.hpp>

namespace vireo::povray {

using geometry::Vec3;

namespace {

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// POV-Ray's `matrix <...>` for world_T_camera: rows are the images of the camera axes in POV
// coordinates, then the translation (POV-Ray applies row vectors: p' = p * M).
std::string pov_matrix(const geometry::Pose& world_T_camera) {
  std::ostringstream m;
  m << "matrix <";
  for (int axis = 0; axis < 3; ++axis) {
    const Vec3 a = pov_from_ned(world_T_camera.linear().col(axis));
    m << num(a.x()) << ", " << num(a.y()) << ", " << num(a.z()) << ", ";
  }
  const Vec3 t = pov_from_ned(world_T_camera.translation());
  m << num(t.x()) << ", " << num(t.y()) << ", " << num(t.z()) << ">";
  return m.str();
}

}  // namespace

// A layer is kept in full while the samples are at most 2 of its texels apart (bilinear texels:
// the structure spans a few) and fades out, to transparent, by 6: the photographs at 24 m, 8 m
// and 2.4 m (texels of 37.5, 12.5 and 3.75 mm) and the gravel (1-5 cm: from 1.5 to 4.5 cm). The
// role of a mip-map's levels (docs/simulator-rendering.md: "a layer fades to its mean past its last
// level"); without it point sampling aliases the layers into noise that differs between the two
// cameras and from frame to frame.
std::string detail_declarations(double sample_spacing_m) {
  auto weight = [sample_spacing_m](double full_m, double gone_m) {
    return std::clamp((gone_m - sample_spacing_m) / (gone_m - full_m), 0.0, 1.0);
  };
  std::ostringstream s;
  s << "#declare Detail24 = " << num(weight(0.075, 0.225)) << ";\n"
    << "#declare Detail8 = " << num(weight(0.025, 0.075)) << ";\n"
    << "#declare Detail2 = " << num(weight(0.0075, 0.0225)) << ";\n"
    << "#declare DetailGravel = " << num(weight(0.015, 0.045)) << ";\n";
  return s.str();
}

Vec3 pov_from_ned(const Vec3& ned) {
  return Vec3(ned.y(), -ned.z(), ned.x());
}

geometry::Pose world_T_body_at(const std::vector<sensor::TruthSample>& truth,
                               std::int64_t stamp_ns) {
  const auto after =
      std::lower_bound(truth.begin(), truth.end(), stamp_ns,
                       [](const sensor::TruthSample& s, std::int64_t t) { return s.stamp_ns < t; });
  const sensor::TruthSample& b = after == truth.end() ? truth.back() : *after;
  const sensor::TruthSample& a = after == truth.begin() || after == truth.end() ? b : *(after - 1);
  const double span = static_cast<double>(b.stamp_ns - a.stamp_ns);
  const double w = span > 0 ? static_cast<double>(stamp_ns - a.stamp_ns) / span : 0.0;
  geometry::Pose pose = geometry::Pose::Identity();
  pose.linear() = a.world_q_body.slerp(w, b.world_q_body).normalized().toRotationMatrix();
  pose.translation() = (1 - w) * a.world_p_m + w * b.world_p_m;
  return pose;
}

std::string pov_vector(const Vec3& v) {
  std::ostringstream s;
  s << "<" << num(v.x()) << ", " << num(v.y()) << ", " << num(v.z()) << ">";
  return s.str();
}

// ---- the parabolic catadioptric camera ------------------------------------------------------

sensor::CameraInfo ParabolicOmni::camera_info(const geometry::Pose& body_T_sensor,
                                              double rate_hz) const {
  sensor::CameraInfo c;
  c.name = "cam_omni";
  c.model = sensor::CameraInfo::Model::omni;
  c.width = width;
  c.height = height;
  c.rate_hz = rate_hz;
  c.body_T_sensor = body_T_sensor;
  c.intrinsics = {1.0, fu_px, fv_px, cu_px, cv_px};
  c.comment =
      "POV-Ray 3.7: paraboloidal mirror seen by an orthographic camera (unified model, xi = 1)";
  c.mask = mask();
  return c;
}

cv::Mat ParabolicOmni::mask() const {
  cv::Mat m(height, width, CV_8UC1, cv::Scalar(0));
  // The rim's last 2 px are excluded: their pixels mix mirror and mount.
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const double r = std::hypot(u - cu_px, v - cv_px);
      if (r >= inner_radius_px && r <= rim_radius_px - 2.0) m.at<unsigned char>(v, u) = 255;
    }
  }
  return m;
}

// Pixel (i, j) of a W x H POV-Ray image is traced at the screen point ((i + 0.5)/W - 0.5,
// 0.5 - (j + 0.5)/H) (verified by povray_geometry_test). The orthographic ray starts at
// location + x right + y up and runs along direction; it must meet the mirror plane at
// P = h ((i - cu)/fu, (j - cv)/fv) (camera frame). So right = (W h / fu) x_cam,
// up = -(H h / fv) y_cam, and the location carries the principal point's offset from the centre
// (W/2 - 0.5, H/2 - 0.5). At S times the resolution (cu' = S cu + (S - 1)/2, fu' = S fu, W' = S W)
// the same expressions give the same vectors, so supersampling needs no other camera.
PovCamera ParabolicOmni::pov_camera(const geometry::Pose& world_T_camera) const {
  const geometry::Mat3& R = world_T_camera.linear();
  const Vec3 x = R.col(0), y = R.col(1), z = R.col(2);
  const double h = mirror_h_m;
  const Vec3 centre_offset = h * ((width / 2.0 - 0.5 - cu_px) / fu_px) * x +
                             h * ((height / 2.0 - 0.5 - cv_px) / fv_px) * y;
  // Rays start 4 h below the focus (past the apex at h/2 and the camera body) and run up, -z.
  const Vec3 start = world_T_camera.translation() + 4.0 * h * z + centre_offset;
  PovCamera c;
  c.orthographic = true;
  c.location = pov_from_ned(start);
  c.direction = pov_from_ned(-z);
  c.right = pov_from_ned((width * h / fu_px) * x);
  c.up = pov_from_ned((-height * h / fv_px) * y);
  return c;
}

std::string ParabolicOmni::objects(const geometry::Pose& world_T_camera) const {
  const double h = mirror_h_m;
  const double rim_m = rim_radius_px * h / std::abs(fu_px);  // radius on the mirror plane
  const double rim_z = h / 2 - rim_m * rim_m / (2 * h);      // the rim's height (z down)
  // The paraboloid x^2 + y^2 + 2 h z - h^2 = 0 in the camera frame (focus at the origin, apex
  // at z = h/2, z down): every point is as far from the focus as from the directrix z = h.
  // In POV coordinates, with p_cam = Q^T (p - t), Q = pov_R_camera, the form p^T A p + b.p + c has
  // A = Q diag(1, 1, 0) Q^T, b = 2 h Q e_z - 2 A t, c = t^T A t - 2 h (Q e_z).t - h^2.
  geometry::Mat3 Q;
  for (int axis = 0; axis < 3; ++axis)
    Q.col(axis) = pov_from_ned(world_T_camera.linear().col(axis));
  const Vec3 t = pov_from_ned(world_T_camera.translation());
  const geometry::Mat3 A = Q * Eigen::Vector3d(1, 1, 0).asDiagonal() * Q.transpose();
  const Vec3 b = 2 * h * Q.col(2) - 2 * A * t;
  const double c = t.dot(A * t) - 2 * h * Q.col(2).dot(t) - h * h;
  std::ostringstream s;
  s << "union {\n"
    << "  quadric { <" << num(A(0, 0)) << ", " << num(A(1, 1)) << ", " << num(A(2, 2)) << ">, <"
    << num(2 * A(0, 1)) << ", " << num(2 * A(0, 2)) << ", " << num(2 * A(1, 2)) << ">, "
    << pov_vector(b) << ", " << num(c) << "\n"
    << "    clipped_by { cylinder { <0, 0, " << num(rim_z - h) << ">, <0, 0, " << num(h) << ">, "
    << num(rim_m) << " " << pov_matrix(world_T_camera) << " } }\n"
    << "    bounded_by { sphere { <0, 0, 0>, " << num(3 * h) << " " << pov_matrix(world_T_camera)
    << " } }\n"
    << "    texture { pigment { rgb 1 } finish { ambient 0 diffuse 0 reflection { "
    << num(reflectance) << " } } } }\n"
    << "  union {\n"
    // The black mount round the rim: what the orthographic camera sees beside the mirror; the
    // mirror's reflections pass it (a real mount sits behind the mirror's rim).
    << "    disc { <0, 0, " << num(rim_z - 0.02 * h) << ">, <0, 0, 1>, " << num(8 * h)
    << " pigment { rgb 0 } finish { ambient 0 diffuse 0 } no_reflection no_shadow }\n"
    // The camera body under the mirror, seen only in the mirror (the image's centre).
    << "    cylinder { <0, 0, " << num(1.5 * h) << ">, <0, 0, " << num(3 * h) << ">, "
    << num(0.75 * h)
    << " pigment { rgb 0.04 } finish { ambient 0.3 diffuse 0.6 } no_image no_shadow }\n"
    << "    " << pov_matrix(world_T_camera) << "\n  }\n}\n";
  return s.str();
}

PovView ParabolicOmni::view(const geometry::Pose& world_T_camera) const {
  PovView v;
  v.camera = pov_camera(geometry::Pose::Identity());
  v.objects = objects(geometry::Pose::Identity());
  // p_canonical = L (p_pov - M t) with L = M R^T M^T: the world as the camera at the identity
  // pose sees it.
  geometry::Mat3 M;
  M << 0, 1, 0, 0, 0, -1, 1, 0, 0;
  const geometry::Mat3 L = M * world_T_camera.linear().transpose() * M.transpose();
  const Vec3 offset = -L * pov_from_ned(world_T_camera.translation());
  auto transform = [&L](const Vec3& t) {
    std::ostringstream m;
    m << "transform { matrix <";
    for (int axis = 0; axis < 3; ++axis) {
      m << num(L(0, axis)) << ", " << num(L(1, axis)) << ", " << num(L(2, axis)) << ", ";
    }
    m << num(t.x()) << ", " << num(t.y()) << ", " << num(t.z()) << "> }";
    return m.str();
  };
  v.world_transform = transform(offset);
  v.world_rotation = transform(Vec3::Zero());
  // >= 0.15 m a pixel on its nearest ground: both fine layers are far below a pixel.
  v.declarations = detail_declarations(0.15);
  return v;
}

// ---- perspective cameras ----------------------------------------------------------------------

PovPinhole PovPinhole::from_hfov(int width, int height, double hfov_rad) {
  PovPinhole p;
  p.width = width;
  p.height = height;
  p.fu_px = p.fv_px = (width / 2.0) / std::tan(hfov_rad / 2.0);
  p.cu_px = width / 2.0 - 0.5;
  p.cv_px = height / 2.0 - 0.5;
  return p;
}

sensor::CameraInfo PovPinhole::camera_info(const std::string& name,
                                           const geometry::Pose& body_T_sensor,
                                           double rate_hz) const {
  sensor::CameraInfo c;
  c.name = name;
  c.model = sensor::CameraInfo::Model::pinhole;
  c.width = width;
  c.height = height;
  c.rate_hz = rate_hz;
  c.body_T_sensor = body_T_sensor;
  c.intrinsics = {fu_px, fv_px, cu_px, cv_px};
  c.comment = "POV-Ray 3.7: down-looking stereo camera (perspective, no distortion)";
  return c;
}

// The ray of pixel (i, j) is direction + ((i + 0.5)/W - 0.5) right + (0.5 - (j + 0.5)/H) up and
// must be parallel to ((i - cu)/fu, (j - cv)/fv, 1) in the camera frame.
PovCamera PovPinhole::pov_camera(const geometry::Pose& world_T_camera) const {
  const geometry::Mat3& R = world_T_camera.linear();
  const Vec3 x = R.col(0), y = R.col(1), z = R.col(2);
  PovCamera c;
  c.location = pov_from_ned(world_T_camera.translation());
  c.direction = pov_from_ned(z + ((width / 2.0 - 0.5 - cu_px) / fu_px) * x +
                             ((height / 2.0 - 0.5 - cv_px) / fv_px) * y);
  c.right = pov_from_ned((width / fu_px) * x);
  c.up = pov_from_ned((-height / fv_px) * y);
  return c;
}

PovView PovPinhole::view(const geometry::Pose& world_T_camera, int supersample) const {
  PovView v;
  v.camera = pov_camera(world_T_camera);
  // The spacing of the ray samples on the ground at the image centre (flat ground at down = 0).
  const double height_m = std::max(0.0, -world_T_camera.translation().z());
  const double cos_axis = std::max(0.2, world_T_camera.linear().col(2).z());
  const double spacing_m = height_m / cos_axis / (std::abs(fu_px) * std::max(1, supersample));
  v.declarations = detail_declarations(spacing_m);
  return v;
}

// ---- the world --------------------------------------------------------------------------------

std::string world_inc(const WorldAssets& assets) {
  std::string s =
      R"POV(// Vireo's world for POV-Ray 3.7 (tests/povray): flat ground at down = 0 (POV y = 0) under
// aerial photographs at four scales, a procedural sky, the sun, hills and tree lines at 0.9-2.5 km.
// POV axes: x = east, y = up, z = north.
#version 3.7;
global_settings { assumed_gamma 1.0 max_trace_level 6 ambient_light rgb 1 }
// Every object is drawn with WorldTransform (the omni camera moves the world, not the mirror).
#ifndef (WorldTransform) #declare WorldTransform = transform { } #end
#ifndef (WorldRotation) #declare WorldRotation = transform { } #end
// Detail weights of the finer ground layers, 0..1 (see world_inc in pov_scene.h).
#ifndef (Detail24) #declare Detail24 = 1; #end
#ifndef (Detail8) #declare Detail8 = 1; #end
#ifndef (Detail2) #declare Detail2 = 1; #end
#ifndef (DetailGravel) #declare DetailGravel = 1; #end

// The sun: 40 deg up, azimuth 135 deg (south-east); outside the omni mirror's view (<= 25 deg).
#declare SunEl = radians(40);
#declare SunAz = radians(135);
#declare SunDir = <cos(SunEl) * sin(SunAz), sin(SunEl), cos(SunEl) * cos(SunAz)>;
light_source { SunDir * 1e7 color rgb <1.0, 0.96, 0.88> * 1.05 parallel point_at <0, 0, 0>
               transform { WorldTransform } }

sky_sphere {
  pigment { gradient y
    color_map { [0.00 rgb <0.80, 0.85, 0.93>] [0.10 rgb <0.58, 0.70, 0.89>]
                [0.40 rgb <0.32, 0.48, 0.81>] [1.00 rgb <0.18, 0.33, 0.70>] } }
  pigment { bozo turbulence 0.75 octaves 6 omega 0.55 lambda 2.2
    color_map { [0.00 rgbt <1, 1, 1, 1>] [0.56 rgbt <1, 1, 1, 1>]
                [0.68 rgbt <0.97, 0.97, 0.98, 0.4>] [0.85 rgbt <0.88, 0.89, 0.92, 0.05>]
                [1.00 rgbt <0.72, 0.74, 0.80, 0>] }
    scale <0.22, 0.05, 0.22> translate <0.3, 0, 0.7> }
  transform { WorldRotation }
}

#declare GroundFinish = finish { ambient 0.32 diffuse 0.72 }
// A 640 x 360 photograph every Period metres, rotated by Angle deg, half transparent at full
// detail (W = 1) and fading linearly to fully transparent as W goes to 0.
#macro PhotoLayer(File, Period, Angle, Offset, W)
  #if (W > 0.001)
  texture { pigment { image_map { png File interpolate 2 transmit all 1 - 0.5 * W }
                      rotate x * 90 scale <Period, 1, Period * 0.5625> rotate y * Angle translate Offset }
            finish { GroundFinish } }
  #end
#end
plane { y, 0
  // A town and its woods, one 640 x 360 photograph every 420 m.
  texture { pigment { image_map { png "@LARGE@" interpolate 2 }
                      rotate x * 90 scale <420, 1, 236.25> translate <-137, 0, -91> }
            finish { GroundFinish } }
  // Three more photographs, half transparent and rotated against each other: the other one every
  // 24 m and 8 m, the first again every 2.4 m (texels of 37.5, 12.5 and 3.75 mm). Real structure
  // (roofs, roads, woods) at every scale the cameras see, from the omni camera's 100 m to the
  // stereo pair's 1.5 m. Then gravel at 1-5 cm, procedural. Each fades out by its weight.
  PhotoLayer("@SMALL@", 24, 37, <5, 0, 3>, Detail24)
  PhotoLayer("@SMALL@", 8, 113, <2, 0, -1>, Detail8)
  PhotoLayer("@LARGE@", 2.4, -61, <1, 0, 2>, Detail2)
  #if (DetailGravel > 0.001)
  texture { pigment { granite turbulence 0.4
                      color_map { [0.0 rgbt <0.08, 0.07, 0.05, 1 - 0.4 * DetailGravel>]
                                  [0.5 rgbt <0.5, 0.48, 0.42, 1>]
                                  [1.0 rgbt <0.95, 0.92, 0.84, 1 - 0.4 * DetailGravel>] }
                      scale 0.06 }
            finish { GroundFinish } }
  #end
  transform { WorldTransform }
}

// Hills 1.8-2.4 km out, up to ~1.2 deg, hazed towards the sky's horizon colour.
#declare Haze = <0.62, 0.70, 0.80>;
#declare HillSeed = seed(11);
#declare I = 0;
#while (I < 30)
  #declare Az = radians(I * 12 + 9 * rand(HillSeed));
  #declare Dist = 1800 + 600 * rand(HillSeed);
  #declare Ht = 10 + 36 * rand(HillSeed);
  #declare Wd = 160 + 240 * rand(HillSeed);
  #declare Col = 0.55 * <0.26, 0.33, 0.22> + 0.45 * Haze;
  sphere { 0, 1 scale <Wd, Ht, Wd * 0.5> rotate y * degrees(Az)
           translate <Dist * sin(Az), 0, Dist * cos(Az)>
           pigment { rgb Col } finish { ambient 0.5 diffuse 0.45 }
           transform { WorldTransform } }
  #declare I = I + 1;
#end

// Tree lines 0.9-1.4 km out: clumps of crowns 6-16 m high.
#declare TreeSeed = seed(23);
#declare J = 0;
#while (J < 420)
  #declare Az = radians(360 * rand(TreeSeed));
  #declare Dist = 900 + 500 * rand(TreeSeed);
  #declare Ht = 6 + 10 * rand(TreeSeed);
  #declare Rad = 3 + 4 * rand(TreeSeed);
  #declare Col = 0.65 * <0.16, 0.24, 0.13> * (0.8 + 0.4 * rand(TreeSeed)) + 0.35 * Haze;
  sphere { <Dist * sin(Az), Ht - Rad, Dist * cos(Az)>, Rad
           pigment { rgb Col } finish { ambient 0.5 diffuse 0.45 } transform { WorldTransform } }
  cylinder { <Dist * sin(Az), 0, Dist * cos(Az)>, <Dist * sin(Az), Ht - Rad, Dist * cos(Az)>, Rad * 0.8
             pigment { rgb Col * 0.8 } finish { ambient 0.5 diffuse 0.45 }
             transform { WorldTransform } }
  #declare J = J + 1;
#end
)POV";
  auto replace = [&s](const std::string& key, const std::string& value) {
    for (std::size_t at = s.find(key); at != std::string::npos; at = s.find(key, at)) {
      s.replace(at, key.size(), value);
    }
  };
  replace("@LARGE@", assets.aerial_large);
  replace("@SMALL@", assets.aerial_small);

  return s;
}

std::string animation_pov(const std::vector<PovView>& views, const std::string& world_inc_file) {
  std::ostringstream s;
  s << "#version 3.7;\n"
    << "// One frame per animation frame: render with +KFI0 +KFF" << views.size() - 1 << ".\n"
    << "#switch (frame_number)\n";
  for (std::size_t i = 0; i < views.size(); ++i) {
    const PovCamera& c = views[i].camera;
    s << "#case (" << i << ")\n"
      << "  camera { " << (c.orthographic ? "orthographic" : "perspective") << " location "
      << pov_vector(c.location) << " direction " << pov_vector(c.direction) << " right "
      << pov_vector(c.right) << " up " << pov_vector(c.up) << " }\n"
      << "  #declare WorldTransform = "
      << (views[i].world_transform.empty() ? std::string("transform { }")
                                           : views[i].world_transform)
      << ";\n"
      << "  #declare WorldRotation = "
      << (views[i].world_rotation.empty() ? std::string("transform { }") : views[i].world_rotation)
      << ";\n"
      << views[i].declarations << views[i].objects << "#break\n";
  }
  s << "#end\n"
    << "#include \"" << world_inc_file << "\"\n";
  return s.str();
}

}  // namespace vireo::povray
