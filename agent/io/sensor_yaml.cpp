// A camera's sensor.yaml (Kalibr/EuRoC style, with Vireo's pan-tilt extension): written with
// yaml-cpp's emitter, read with text::yaml's checks (an error names the file, line and field).
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>
#include <vector>

#include "io/dataset.h"
#include "io/dataset_csv.h"
#include "io/png.h"
#include "text/yaml_fields.h"

namespace vireo::io {

using sensor::CameraInfo;
using sensor::PanTiltMount;

using base::Result;

namespace {

/// The longest side a sensor.yaml may give (its pixel count is capped by kMaxImagePixels too).
constexpr int kMaxSensorSidePx = 16384;

void emit_numbers(YAML::Emitter& out, const std::vector<double>& v) {
  out << YAML::Flow << YAML::BeginSeq;
  for (double x : v) out << format_double(x);
  out << YAML::EndSeq;
}

std::vector<double> pose_data(const geometry::Pose& T) {
  std::vector<double> d;
  const Eigen::Matrix4d M = T.matrix();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) d.push_back(M(r, c) == 0 ? 0.0 : M(r, c));  // no "-0"
  }
  return d;
}

void emit_pose(YAML::Emitter& out, const char* key, const geometry::Pose& T) {
  out << YAML::Key << key << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "cols" << YAML::Value << 4;
  out << YAML::Key << "rows" << YAML::Value << 4;
  out << YAML::Key << "data" << YAML::Value;
  emit_numbers(out, pose_data(T));
  out << YAML::EndMap;
}

geometry::Pose parse_pose(text::yaml::Map& parent, const std::string& key) {
  if (!parent.has(key)) parent.fail(key, "missing");
  text::yaml::Map m = parent.map(key);
  if (m.has("cols") && m.integer("cols") != 4) m.fail("cols", "expected 4");
  if (m.has("rows") && m.integer("rows") != 4) m.fail("rows", "expected 4");
  const std::vector<double> d = m.numbers("data", 16);
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) M(r, c) = d[4 * r + c];
  }
  if (std::abs(M(3, 0)) > 1e-9 || std::abs(M(3, 1)) > 1e-9 || std::abs(M(3, 2)) > 1e-9 ||
      std::abs(M(3, 3) - 1) > 1e-9) {
    m.fail("data", "last row must be [0, 0, 0, 1]");
  }
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      R.determinant() < 0) {
    m.fail("data", "the rotation part is not a rotation (orthonormal, determinant +1)");
  }
  geometry::Pose T = geometry::Pose::Identity();
  T.matrix() = M;
  return T;
}

// resolution: [width, height], whole pixels, within the image bounds the readers allocate.
void parse_resolution(text::yaml::Map& m, CameraInfo& c) {
  // Checked as doubles: casting 1e20 or -1e20 to int first is undefined behaviour.
  const std::vector<double> res = m.numbers("resolution", 2);
  for (int i = 0; i < 2; ++i) {
    if (!(res[i] >= 1 && res[i] <= kMaxSensorSidePx && res[i] == std::floor(res[i]))) {
      m.fail("resolution", std::string(i == 0 ? "width" : "height") +
                               " must be a whole number of pixels in 1.." +
                               std::to_string(kMaxSensorSidePx) + ", got '" +
                               m.node("resolution")[i].Scalar() + "'");
    }
  }
  c.width = static_cast<int>(res[0]);
  c.height = static_cast<int>(res[1]);
  if (static_cast<double>(c.width) * c.height > kMaxImagePixels) {
    m.fail("resolution",
           std::to_string(c.width) + "x" + std::to_string(c.height) + " is larger than 64 Mpx");
  }
}

// camera_model and its intrinsics: pinhole fu fv cu cv, omni xi fu fv cu cv.
void parse_model(text::yaml::Map& m, CameraInfo& c) {
  const std::string model = m.text("camera_model");
  if (model == "pinhole") {
    c.model = CameraInfo::Model::pinhole;
  } else if (model == "omni") {
    c.model = CameraInfo::Model::omni;
  } else {
    m.fail("camera_model", "unsupported '" + model + "' (Vireo reads pinhole and omni)");
  }
  const int n = c.model == CameraInfo::Model::omni ? 5 : 4;
  c.intrinsics = m.numbers("intrinsics", -1);
  if (static_cast<int>(c.intrinsics.size()) != n) {
    m.fail("intrinsics", "expected " + std::to_string(n) + " numbers (" +
                             (n == 5 ? "xi, fu, fv, cu, cv" : "fu, fv, cu, cv") + ") for " + model +
                             ", got " + std::to_string(c.intrinsics.size()));
  }
  const int fu = n == 5 ? 1 : 0;
  if (c.intrinsics[fu] == 0 || c.intrinsics[fu + 1] == 0)
    m.fail("intrinsics", "a focal length is 0");
  if (c.model == CameraInfo::Model::pinhole && (c.intrinsics[0] < 0 || c.intrinsics[1] < 0)) {
    m.fail("intrinsics", "pinhole focal lengths must be positive");
  }
}

// distortion_model (radial-tangential, its alias radtan, or none) and its coefficients.
void parse_distortion(text::yaml::Map& m, CameraInfo& c) {
  c.distortion_model = m.text("distortion_model", "radial-tangential");
  if (c.distortion_model == "radtan") c.distortion_model = "radial-tangential";
  if (c.distortion_model == "none") {
    c.distortion_coefficients = {0, 0, 0, 0};
    m.node("distortion_coefficients");
  } else if (c.distortion_model == "radial-tangential") {
    c.distortion_coefficients = m.has("distortion_coefficients")
                                    ? m.numbers("distortion_coefficients", 4)
                                    : std::vector<double>{0, 0, 0, 0};
  } else {
    m.fail("distortion_model",
           "unsupported '" + c.distortion_model + "' (Vireo reads radial-tangential and none)");
  }
}

// Vireo's pantilt: block (frame_source.h, PanTiltMount).
PanTiltMount parse_pantilt(text::yaml::Map& p) {
  PanTiltMount mount;
  mount.body_T_platform = parse_pose(p, "T_B_platform");
  mount.platform_T_camera = parse_pose(p, "T_platform_S");
  const auto pan = p.numbers("pan_range_rad", 2);
  const auto tilt = p.numbers("tilt_range_rad", 2);
  mount.pan_min_rad = pan[0];
  mount.pan_max_rad = pan[1];
  mount.tilt_min_rad = tilt[0];
  mount.tilt_max_rad = tilt[1];
  return mount;
}

}  // namespace

std::string sensor_yaml(const CameraInfo& cam) {
  YAML::Emitter out;
  out << YAML::Comment("General sensor definitions (Kalibr/EuRoC style, written by Vireo).");
  out << YAML::Newline;
  out << YAML::BeginMap;
  out << YAML::Key << "sensor_type" << YAML::Value << "camera";
  out << YAML::Key << "comment" << YAML::Value << (cam.comment.empty() ? cam.name : cam.comment);
  out << YAML::Newline
      << YAML::Comment("Sensor extrinsics wrt. the body frame (FRD): body_T_sensor.");
  emit_pose(out, "T_BS", cam.body_T_sensor);
  out << YAML::Newline << YAML::Comment("Camera specific definitions.");
  out << YAML::Key << "rate_hz" << YAML::Value << format_double(cam.rate_hz);
  out << YAML::Key << "resolution" << YAML::Value << YAML::Flow << YAML::BeginSeq << cam.width
      << cam.height << YAML::EndSeq;
  const bool omni = cam.model == CameraInfo::Model::omni;
  out << YAML::Key << "camera_model" << YAML::Value << (omni ? "omni" : "pinhole");
  out << YAML::Key << "intrinsics" << YAML::Value;
  emit_numbers(out, cam.intrinsics);
  out << YAML::Comment(omni ? "xi, fu, fv, cu, cv" : "fu, fv, cu, cv");
  out << YAML::Key << "distortion_model" << YAML::Value << cam.distortion_model;
  out << YAML::Key << "distortion_coefficients" << YAML::Value;
  emit_numbers(out, cam.distortion_coefficients);
  out << YAML::Comment("k1, k2, p1, p2");
  if (!cam.mask.empty()) {
    out << YAML::Key << "mask" << YAML::Value << "mask.png";
    out << YAML::Comment("non-zero = usable pixel");
  }
  if (cam.pantilt) {
    const PanTiltMount& m = *cam.pantilt;
    out << YAML::Newline
        << YAML::Comment(
               "Vireo: on the pan-tilt platform. T_BS above holds at pan = tilt = 0; at "
               "the angles of pantilt0/data.csv, T_BS = T_B_platform * Rz(pan) * "
               "Ry(-tilt) * T_platform_S.");
    out << YAML::Key << "pantilt" << YAML::Value << YAML::BeginMap;
    emit_pose(out, "T_B_platform", m.body_T_platform);
    emit_pose(out, "T_platform_S", m.platform_T_camera);
    out << YAML::Key << "pan_range_rad" << YAML::Value;
    emit_numbers(out, {m.pan_min_rad, m.pan_max_rad});
    out << YAML::Key << "tilt_range_rad" << YAML::Value;
    emit_numbers(out, {m.tilt_min_rad, m.tilt_max_rad});
    out << YAML::Key << "stream" << YAML::Value << detail::kPanTiltDir;
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

Result<ParsedSensor, std::string> parse_sensor_yaml(const std::string& text,
                                                    const std::string& source) {
  using text::yaml::Map;
  try {
    Map m(text::yaml::load_document(text, source), source, "");
    ParsedSensor out;
    CameraInfo& c = out.camera;
    if (m.has("sensor_type") && m.text("sensor_type") != "camera") {
      m.fail("sensor_type", "expected camera, got '" + m.text("sensor_type") + "'");
    }
    c.comment = m.text("comment", "");
    c.body_T_sensor = parse_pose(m, "T_BS");
    c.rate_hz = m.number("rate_hz");
    if (!(c.rate_hz > 0)) m.fail("rate_hz", "must be positive");
    parse_resolution(m, c);
    parse_model(m, c);
    parse_distortion(m, c);
    out.mask_file = m.text("mask", "");
    if (auto p = m.map_if("pantilt")) c.pantilt = parse_pantilt(*p);
    return out;
  } catch (const text::yaml::FieldError& e) {
    return std::string(e.what());
  }
}

}  // namespace vireo::io
