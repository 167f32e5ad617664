#include "sim/source.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "sim/rig.h"

namespace vireo::sim {

using sensor::CameraInfo;
using sensor::Frame;
using sensor::PanTiltMount;
namespace fs = std::filesystem;

CameraInfo camera_info(const CameraSpec& spec, const PanTiltParams& pantilt, const cv::Mat& mask) {
  CameraInfo c;
  c.name = spec.name;
  c.width = spec.width();
  c.height = spec.height();
  c.rate_hz = spec.rate_hz;
  c.body_T_sensor = spec.body_T_sensor;
  if (spec.model == CameraModel::omni) {
    // The renderer uses spec.omni (Vireo's description); sensor.yaml may give the other one.
    const camera::OmniCamera o =
        spec.omni_opencv_convention ? spec.omni.other_handedness() : spec.omni;
    c.model = CameraInfo::Model::omni;
    c.intrinsics = {o.xi, o.fu, o.fv, o.cu, o.cv};
    c.distortion_coefficients = {o.k1, o.k2, o.p1, o.p2};
    c.comment =
        spec.omni_opencv_convention
            ? "Vireo simulator: omnidirectional camera (unified model, mirror axis = body "
              "z), described as OpenCV/Kalibr do (fv > 0: y-flipped frame)"
            : "Vireo simulator: omnidirectional camera (unified model, mirror axis = body z)";
    c.mask = mask;
  } else {
    const camera::PinholeCamera& p = spec.pinhole;
    c.model = CameraInfo::Model::pinhole;
    c.intrinsics = {p.fu, p.fv, p.cu, p.cv};
    c.distortion_coefficients = {p.k1, p.k2, p.p1, p.p2};
    c.comment = spec.on_pantilt ? "Vireo simulator: tracking camera on the pan-tilt platform"
                                : "Vireo simulator: down-looking stereo camera";
  }
  if (spec.on_pantilt) {
    PanTiltMount m;
    m.body_T_platform = geometry::Pose::Identity();
    m.body_T_platform.translate(pantilt.body_t_platform_m);
    m.platform_T_camera = geometry::Pose::Identity();
    m.platform_T_camera.translate(geometry::Vec3(pantilt.camera_offset_m, 0, 0));
    m.platform_T_camera.rotate(line_of_sight_R_camera());
    m.pan_min_rad = pantilt.pan.min_rad;
    m.pan_max_rad = pantilt.pan.max_rad;
    m.tilt_min_rad = pantilt.tilt.min_rad;
    m.tilt_max_rad = pantilt.tilt.max_rad;
    c.pantilt = m;
  }
  return c;
}

SimulatorSource::SimulatorSource(const Scenario& scenario, const SimulatorOptions& options)
    : sim_(scenario, options), options_(options) {
  for (std::size_t i = 0; i < scenario.cameras.size(); ++i) {
    if (!scenario.cameras[i].enabled) continue;
    cameras_.push_back(
        camera_info(scenario.cameras[i], scenario.pantilt, sim_.mask(static_cast<int>(i))));
  }
}

std::optional<sensor::Event> SimulatorSource::next() {
  {
    std::lock_guard lock(mutex_);
    if (pantilt_cmd_) sim_.command_pantilt(pantilt_cmd_->first, pantilt_cmd_->second);
    if (heading_cmd_) {
      if (*heading_cmd_) {
        sim_.command_heading(**heading_cmd_);
      } else {
        sim_.release_heading();
      }
    }
    pantilt_cmd_.reset();
    heading_cmd_.reset();
  }
  std::optional<Event> e = sim_.next();
  if (!e) return std::nullopt;
  if (auto* f = std::get_if<CameraFrame>(&*e)) {
    Frame out;
    out.camera = f->camera;
    out.camera_index = camera_index(cameras_, f->camera);
    out.stamp_ns = f->stamp_ns;
    out.sequence = f->sequence;
    out.image = std::move(f->image);
    return out;
  }
  return std::visit(
      [](auto&& v) -> sensor::Event {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, CameraFrame>) {
          return Frame{};  // handled above
        } else {
          return v;
        }
      },
      std::move(*e));
}

std::optional<std::pair<std::int64_t, std::int64_t>> SimulatorSource::span_ns() const {
  if (options_.duration_s <= 0) return std::nullopt;
  return std::make_pair(std::int64_t{0}, static_cast<std::int64_t>(options_.duration_s * 1e9));
}

std::string SimulatorSource::description() const {
  return "sim:" + sim_.scenario().name + " (seed " + std::to_string(options_.seed) + ")";
}

void SimulatorSource::command_pantilt(double pan_cmd, double tilt_cmd) {
  std::lock_guard lock(mutex_);
  pantilt_cmd_ = {pan_cmd, tilt_cmd};
}

void SimulatorSource::command_heading(double yaw_rad) {
  std::lock_guard lock(mutex_);
  heading_cmd_ = std::optional<double>(yaw_rad);
}

void SimulatorSource::release_heading() {
  std::lock_guard lock(mutex_);
  heading_cmd_ = std::optional<double>();
}

std::vector<std::string> scenario_names(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

base::Result<Scenario, std::string> load_scenario(const std::string& name, const fs::path& dir) {
  fs::path path;
  const bool is_path = name.find('/') != std::string::npos ||
                       (name.size() > 5 && name.substr(name.size() - 5) == ".yaml");
  path = is_path ? fs::path(name) : dir / (name + ".yaml");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (is_path) return path.string() + ": cannot read";
    std::string known;
    for (const auto& n : scenario_names(dir)) known += (known.empty() ? "" : ", ") + n;
    return "unknown scenario '" + name +
           "' (known: " + (known.empty() ? "none found in " + dir.string() : known) + ")";
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), path.string());
}

}  // namespace vireo::sim
