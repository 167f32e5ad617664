#include "sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "text/yaml_fields.h"

namespace vireo::sim {

using geometry::rad;
using geometry::Vec3;
namespace yaml = text::yaml;
using yaml::Map;

std::string to_string(PilotMode m) {
  switch (m) {
    case PilotMode::manual:
      return "manual";
    case PilotMode::waypoints:
      return "waypoints";
    case PilotMode::hover:
      return "hover";
  }
  return "?";
}

Scenario default_scenario() {
  Scenario s;
  s.hover = {s.start_world_p_m, s.start_yaw_rad, 5.0};
  s.manual.home_world_p_m = s.start_world_p_m;
  s.manual.home_yaw_rad = s.start_yaw_rad;
  s.cameras = default_rig(s.rig, s.pantilt);
  return s;
}

namespace {

Vec3 vec3(Map& m, const std::string& key, const Vec3& fallback) {
  const auto v = m.numbers_if(key, 3);
  return v ? Vec3((*v)[0], (*v)[1], (*v)[2]) : fallback;
}

/// A ground point: [north, east] or [north, east, down] (down must be 0: on the ground).
Vec3 ground_point(const YAML::Node& n, const std::string& source, const std::string& path) {
  if (!n.IsDefined() || !n.IsSequence() || (n.size() != 2 && n.size() != 3)) {
    throw yaml::FieldError(yaml::field_message(source, n.IsDefined() ? n.Mark().line + 1 : 0, path,
                                               "expected [north, east] or [north, east, down]"));
  }
  Vec3 p(yaml::as_number(n[0], source, path + "[0]"), yaml::as_number(n[1], source, path + "[1]"),
         0);
  if (n.size() == 3 && yaml::as_number(n[2], source, path + "[2]") != 0) {
    throw yaml::FieldError(yaml::field_message(source, n.Mark().line + 1, path,
                                               "targets stand on the ground: down must be 0"));
  }
  return p;
}

double rate(Map& m, const std::string& key, double fallback) {
  return m.number_in(key, fallback, 0.1, 2000);
}

void parse_world(Map w, Scenario& s) {
  auto& c = s.world;
  c.cloud_cover = w.number_in("cloud_cover", c.cloud_cover, 0, 1);
  c.sun_elevation_rad =
      rad(w.number_in("sun_elevation_deg", geometry::deg(c.sun_elevation_rad), -10, 90));
  c.sun_azimuth_rad =
      rad(w.number_in("sun_azimuth_deg", geometry::deg(c.sun_azimuth_rad), -360, 360));
  c.hills_max_elevation_rad =
      rad(w.number_in("hills_max_elevation_deg", geometry::deg(c.hills_max_elevation_rad), 0, 28));
  c.haze_distance_m = w.number_in("haze_distance_m", c.haze_distance_m, 1, 1e6);
  c.ground_texture_scale = w.number_in("ground_texture_scale", c.ground_texture_scale, 0.01, 100);
  c.ground_detail_contrast = w.number_in("ground_detail_contrast", c.ground_detail_contrast, 0, 1);
  w.finish();
}

void parse_wind(Map w, Scenario& s) {
  s.wind.mean_ned_mps = vec3(w, "mean_ned_mps", s.wind.mean_ned_mps);
  s.wind.gust_sigma_mps = w.number_in("gust_sigma_mps", s.wind.gust_sigma_mps, 0, 20);
  s.wind.gust_tau_s = w.number_in("gust_tau_s", s.wind.gust_tau_s, 0.05, 1000);
  s.wind.vertical_fraction = w.number_in("vertical_fraction", s.wind.vertical_fraction, 0, 1);
  w.finish();
}

void parse_vibration(Map v, Scenario& s) {
  s.vibration.rotor_hz = v.number_in("rotor_hz", s.vibration.rotor_hz, 1, 200);
  s.vibration.tone_rad = rad(v.number_in("tone_deg", geometry::deg(s.vibration.tone_rad), 0, 5));
  s.vibration.broadband_rad =
      rad(v.number_in("broadband_deg", geometry::deg(s.vibration.broadband_rad), 0, 5));
  v.finish();
}

void parse_vehicle(Map v, Scenario& s) {
  s.start_world_p_m = vec3(v, "position_ned_m", s.start_world_p_m);
  if (s.start_world_p_m.z() >= -0.5) {
    v.fail("position_ned_m",
           "the vehicle must start at least 0.5 m above the ground (down < -0.5)");
  }
  s.start_yaw_rad = rad(v.number_in("yaw_deg", geometry::deg(s.start_yaw_rad), -360, 360));
  s.vehicle.mass_kg = v.number_in("mass_kg", s.vehicle.mass_kg, 0.1, 500);
  s.vehicle.inertia_kgm2 = vec3(v, "inertia_kgm2", s.vehicle.inertia_kgm2);
  for (int i = 0; i < 3; ++i) {
    if (!(s.vehicle.inertia_kgm2[i] > 0)) v.fail("inertia_kgm2", "moments must be positive");
  }
  s.flight_controller.attitude_wn_radps =
      v.number_in("attitude_wn_radps", s.flight_controller.attitude_wn_radps, 0.5, 50);
  s.flight_controller.attitude_zeta =
      v.number_in("attitude_zeta", s.flight_controller.attitude_zeta, 0.1, 3);
  s.flight_controller.yaw_rate_gain_per_s =
      v.number_in("yaw_rate_gain_per_s", s.flight_controller.yaw_rate_gain_per_s, 0.5, 50);
  v.finish();
}

const char* const kManualKeys[] = {"roll_amplitude_deg", "pitch_amplitude_deg",
                                   "yaw_turn_rate_dps",  "hand_time_constant_s",
                                   "recovery_s",         "home_ned_m"};
const char* const kWaypointKeys[] = {"waypoints", "loop", "acceptance_radius_m"};
const char* const kHoverKeys[] = {"position_ned_m", "yaw_deg"};

void parse_pilot(Map p, Scenario& s) {
  const std::string mode = p.text("mode", "hover");
  if (mode == "manual") {
    s.pilot = PilotMode::manual;
  } else if (mode == "waypoints") {
    s.pilot = PilotMode::waypoints;
  } else if (mode == "hover") {
    s.pilot = PilotMode::hover;
  } else {
    p.fail("mode", "expected one of manual, waypoints, hover, got '" + mode + "'");
  }
  const auto reject = [&](const auto& keys) {
    for (const char* k : keys) {
      if (p.has(k)) p.fail(k, "not used in mode '" + mode + "'");
    }
  };
  if (s.pilot != PilotMode::manual) reject(kManualKeys);
  if (s.pilot != PilotMode::waypoints) reject(kWaypointKeys);
  if (s.pilot != PilotMode::hover) reject(kHoverKeys);

  switch (s.pilot) {
    case PilotMode::manual: {
      auto& m = s.manual;
      m.roll_amplitude_rad =
          rad(p.number_in("roll_amplitude_deg", geometry::deg(m.roll_amplitude_rad), 0, 35));
      m.pitch_amplitude_rad =
          rad(p.number_in("pitch_amplitude_deg", geometry::deg(m.pitch_amplitude_rad), 0, 35));
      m.yaw_turn_rate_radps =
          rad(p.number_in("yaw_turn_rate_dps", geometry::deg(m.yaw_turn_rate_radps), 5, 110));
      m.hand_time_constant_s = p.number_in("hand_time_constant_s", m.hand_time_constant_s, 0.02, 2);
      m.recovery_s = p.number_in("recovery_s", m.recovery_s, 0.5, 30);
      m.home_world_p_m = vec3(p, "home_ned_m", s.start_world_p_m);
      break;
    }
    case PilotMode::waypoints: {
      s.waypoints.loop = p.boolean("loop", false);
      s.waypoints.acceptance_radius_m =
          p.number_in("acceptance_radius_m", s.waypoints.acceptance_radius_m, 0.1, 100);
      const YAML::Node list = p.node("waypoints");
      if (!list.IsDefined() || list.IsNull()) p.fail("waypoints", "missing");
      if (!list.IsSequence() || list.size() == 0) p.fail("waypoints", "expected a non-empty list");
      for (std::size_t i = 0; i < list.size(); ++i) {
        Map w = yaml::element(list, i, p.source(), p.path("waypoints"));
        Waypoint wp;
        const auto pos = w.numbers("position_ned_m", 3);
        wp.world_p_m = Vec3(pos[0], pos[1], pos[2]);
        if (wp.world_p_m.z() >= -0.5)
          w.fail("position_ned_m", "must be at least 0.5 m above the ground");
        if (w.has("yaw_deg")) wp.yaw_rad = rad(w.number_in("yaw_deg", 0, -360, 360));
        wp.speed_mps = w.number_in("speed_mps", wp.speed_mps, 0.1, 20);
        wp.hold_s = w.number_in("hold_s", wp.hold_s, 0, 3600);
        w.finish();
        s.waypoints.waypoints.push_back(wp);
      }
      break;
    }
    case PilotMode::hover:
      s.hover.world_p_m = vec3(p, "position_ned_m", s.start_world_p_m);
      if (s.hover.world_p_m.z() >= -0.5)
        p.fail("position_ned_m", "must be at least 0.5 m above the ground");
      s.hover.yaw_rad = rad(p.number_in("yaw_deg", geometry::deg(s.start_yaw_rad), -360, 360));
      break;
  }
  p.finish();
}

void parse_pantilt(Map p, Scenario& s) {
  auto& pt = s.pantilt;
  pt.initial_pan_cmd = p.number_in("pan_cmd", pt.initial_pan_cmd, 0, 255);
  pt.initial_tilt_cmd = p.number_in("tilt_cmd", pt.initial_tilt_cmd, 0, 255);
  if (const auto r = p.numbers_if("pan_range_deg", 2)) {
    if (!((*r)[0] < (*r)[1])) p.fail("pan_range_deg", "expected [min, max] with min < max");
    pt.pan.min_rad = rad((*r)[0]);
    pt.pan.max_rad = rad((*r)[1]);
  }
  if (const auto r = p.numbers_if("tilt_range_deg", 2)) {
    if (!((*r)[0] < (*r)[1])) p.fail("tilt_range_deg", "expected [min, max] with min < max");
    pt.tilt.min_rad = rad((*r)[0]);
    pt.tilt.max_rad = rad((*r)[1]);
  }
  const double rate_dps =
      p.number_in("max_rate_dps", geometry::deg(pt.pan.max_rate_radps), 1, 2000);
  pt.pan.max_rate_radps = pt.tilt.max_rate_radps = rad(rate_dps);
  pt.pan.lag_s = pt.tilt.lag_s = p.number_in("lag_s", pt.pan.lag_s, 0.001, 5);
  pt.body_t_platform_m = vec3(p, "mount_body_m", pt.body_t_platform_m);
  p.finish();
}

void parse_sensors(Map m, Scenario& s) {
  s.physics_rate_hz = m.number_in("physics_rate_hz", s.physics_rate_hz, 100, 5000);
  s.truth_rate_hz = rate(m, "truth_rate_hz", s.truth_rate_hz);
  s.pantilt_rate_hz = rate(m, "pantilt_rate_hz", s.pantilt_rate_hz);
  if (auto o = m.map_if("onboard")) {
    auto& p = s.onboard;
    p.rate_hz = rate(*o, "rate_hz", p.rate_hz);
    p.latency_s = o->number_in("latency_s", p.latency_s, 0, 1);
    p.roll_pitch_noise_rad =
        rad(o->number_in("roll_pitch_noise_deg", geometry::deg(p.roll_pitch_noise_rad), 0, 10));
    p.roll_pitch_bias_rad =
        rad(o->number_in("roll_pitch_bias_deg", geometry::deg(p.roll_pitch_bias_rad), 0, 10));
    p.yaw_noise_rad = rad(o->number_in("yaw_noise_deg", geometry::deg(p.yaw_noise_rad), 0, 10));
    p.yaw_bias_rad = rad(o->number_in("yaw_bias_deg", geometry::deg(p.yaw_bias_rad), 0, 30));
    p.position_noise_m = o->number_in("position_noise_m", p.position_noise_m, 0, 100);
    p.position_bias_m = o->number_in("position_bias_m", p.position_bias_m, 0, 100);
    p.velocity_noise_mps = o->number_in("velocity_noise_mps", p.velocity_noise_mps, 0, 100);
    o->finish();
  }
  if (auto g = m.map_if("gps")) {
    auto& p = s.gps;
    p.rate_hz = rate(*g, "rate_hz", p.rate_hz);
    p.horizontal_noise_m = g->number_in("horizontal_noise_m", p.horizontal_noise_m, 0, 100);
    p.vertical_noise_m = g->number_in("vertical_noise_m", p.vertical_noise_m, 0, 100);
    p.horizontal_bias_m = g->number_in("horizontal_bias_m", p.horizontal_bias_m, 0, 100);
    p.vertical_bias_m = g->number_in("vertical_bias_m", p.vertical_bias_m, 0, 100);
    g->finish();
  }
  if (s.onboard.latency_s * s.physics_rate_hz > 2000) {
    m.fail("onboard", "latency too long for the physics rate");
  }
  m.finish();
}

void parse_targets(Map& root, Scenario& s) {
  const YAML::Node list = root.node("targets");
  if (!list.IsDefined() || list.IsNull()) return;
  if (!list.IsSequence()) root.fail("targets", "expected a list");
  for (std::size_t i = 0; i < list.size(); ++i) {
    Map t = yaml::element(list, i, root.source(), "targets");
    TargetSpec spec;
    const std::string kind = t.text("kind");
    if (kind == "ground_mark") {
      spec.kind = TargetKind::ground_mark;
      spec.world_p_m = ground_point(t.node("position_ned_m"), t.source(), t.path("position_ned_m"));
      spec.yaw_rad = rad(t.number_in("yaw_deg", 0, -360, 360));
    } else if (kind == "van") {
      spec.kind = TargetKind::van;
      const YAML::Node path = t.node("path_ned_m");
      if (!path.IsDefined() || !path.IsSequence() || path.size() < 2) {
        t.fail("path_ned_m", "expected a list of at least 2 points [north, east]");
      }
      for (std::size_t k = 0; k < path.size(); ++k) {
        spec.path_m.push_back(ground_point(path[k], t.source(),
                                           t.path("path_ned_m") + "[" + std::to_string(k) + "]"));
      }
      spec.closed = t.boolean("closed", true);
      spec.speed_mps = t.number_in("speed_mps", spec.speed_mps, 0, 40);
      spec.start_offset_m = t.number_in("start_offset_m", 0, -1e6, 1e6);
    } else {
      t.fail("kind", "expected ground_mark or van, got '" + kind + "'");
    }
    t.finish();
    s.targets.push_back(spec);
  }
}

camera::MirrorKind mirror_kind(Map& m, const std::string& key) {
  const std::string k = m.text(key);
  if (k == "parabolic") return camera::MirrorKind::parabolic;
  if (k == "hyperbolic") return camera::MirrorKind::hyperbolic;
  if (k == "elliptical") return camera::MirrorKind::elliptical;
  if (k == "planar") return camera::MirrorKind::planar;
  m.fail(key, "expected parabolic, hyperbolic, elliptical or planar, got '" + k + "'");
}

void scale_pinhole(camera::PinholeCamera& c, int w, int h) {
  const double sx = static_cast<double>(w) / c.width, sy = static_cast<double>(h) / c.height;
  c.fu *= sx;
  c.fv *= sy;
  c.cu = (c.cu + 0.5) * sx - 0.5;
  c.cv = (c.cv + 0.5) * sy - 0.5;
  c.width = w;
  c.height = h;
}

void parse_effects(Map& c, CameraSpec& spec, const std::vector<CameraSpec>& rig,
                   std::size_t index) {
  CameraEffects& fx = spec.effects;
  fx.exposure_s = c.number_in("exposure_s", fx.exposure_s, 0, 0.1);
  fx.gain = c.number_in("gain", fx.gain, 0.1, 10);
  fx.offset = c.number_in("offset", fx.offset, -64, 64);
  fx.shot_noise_gain = c.number_in("shot_noise_gain", fx.shot_noise_gain, 0, 4);
  if (c.has("jpeg_quality")) {
    const long q = c.integer("jpeg_quality");
    if (q < 1 || q > 100) {
      c.fail("jpeg_quality", "must be within 1..100, got " + std::to_string(q));
    }
    fx.jpeg_quality = static_cast<int>(q);
  }
  if (auto a = c.map_if("auto_exposure")) {
    AutoExposureParams& p = fx.auto_exposure;
    p.enabled = a->boolean("enabled", true);
    p.target = a->number_in("target", p.target, 10, 245);
    p.loop_gain = a->number_in("loop_gain", p.loop_gain, 0.01, 0.95);
    const long d = a->integer("delay_frames", p.delay_frames);
    if (d < 0 || d > 5) a->fail("delay_frames", "must be within 0..5, got " + std::to_string(d));
    p.delay_frames = static_cast<int>(d);
    p.min = a->number_in("min", p.min, 0.05, 1);
    p.max = a->number_in("max", p.max, 1, 20);
    a->finish();
  }
  if (auto w = c.map_if("exposure_swing")) {
    fx.swing.amplitude = w->number_in("amplitude", fx.swing.amplitude, 0, 0.5);
    fx.swing.period_s = w->number_in("period_s", fx.swing.period_s, 0, 3600);
    w->finish();
  }
  if (auto v = c.map_if("vignetting")) {
    const std::string model = v->text("model");
    render::Vignetting& vg = fx.vignetting;
    if (model == "cos4") {
      if (spec.model != CameraModel::pinhole) {
        v->fail("model",
                "cos4 needs a pinhole camera (the lens angle of a mirror pixel is not "
                "its ray's); use polynomial");
      }
      vg.model = render::Vignetting::Model::cos4;
      vg.strength = v->number_in("strength", 1, 0, 1);
    } else if (model == "polynomial") {
      vg.model = render::Vignetting::Model::polynomial;
      vg.k2 = v->number_in("k2", 0, -1, 1);
      vg.k4 = v->number_in("k4", 0, -1, 1);
      const double corner = 1 + vg.k2 + vg.k4;
      if (!(corner >= 0.05 && corner <= 2)) {
        std::ostringstream m;
        m << "the gain at the corner, 1 + k2 + k4 = " << corner << ", must be within 0.05..2";
        v->fail("k4", m.str());
      }
    } else if (model != "none") {
      v->fail("model", "expected none, cos4 or polynomial, got '" + model + "'");
    }
    v->finish();
  }
  if (c.has("exposure_from")) {
    const std::string from = c.text("exposure_from");
    const auto it = std::find_if(rig.begin(), rig.begin() + static_cast<long>(index),
                                 [&](const CameraSpec& o) { return o.name == from; });
    if (it == rig.begin() + static_cast<long>(index)) {
      c.fail("exposure_from", "expected a camera before this one in the rig, got '" + from + "'");
    }
    if (it->rate_hz != spec.rate_hz || !it->enabled) {
      c.fail("exposure_from", "'" + from + "' must be enabled and run at this camera's rate");
    }
    if (!it->effects.exposure_from.empty()) {
      c.fail("exposure_from", "'" + from + "' takes its exposure from another camera itself");
    }
    if (fx.auto_exposure.enabled || fx.swing.amplitude > 0) {
      c.fail("exposure_from", "a camera that takes its exposure from '" + from +
                                  "' has no auto_exposure or exposure_swing of its own");
    }
    fx.exposure_from = from;
  }
}

void parse_camera(Map c, CameraSpec& spec, const std::vector<CameraSpec>& rig, std::size_t index) {
  spec.enabled = c.boolean("enabled", spec.enabled);
  spec.rate_hz = rate(c, "rate_hz", spec.rate_hz);
  spec.noise_sigma = c.number_in("noise_sigma", spec.noise_sigma, 0, 50);
  spec.blur_sigma_px = c.number_in("blur_sigma_px", spec.blur_sigma_px, 0, 10);
  spec.exposure_variation = c.number_in("exposure_variation", spec.exposure_variation, 0, 0.5);
  spec.drop_probability = c.number_in("drop_probability", spec.drop_probability, 0, 0.9);
  std::optional<std::pair<int, int>> resolution;
  if (const auto r = c.numbers_if("resolution", 2)) {
    const int w = static_cast<int>((*r)[0]), h = static_cast<int>((*r)[1]);
    if (w != (*r)[0] || h != (*r)[1] || w < 16 || h < 16 || w > 4096 || h > 4096) {
      c.fail("resolution", "expected [width, height], integers in 16..4096");
    }
    resolution = {w, h};
  }
  if (spec.model == CameraModel::pinhole) {
    if (c.has("hfov_deg")) {
      const double hfov = rad(c.number_in("hfov_deg", 60, 5, 170));
      const auto k = camera::pinhole_from_fov(spec.pinhole.width, spec.pinhole.height, hfov);
      spec.pinhole.fu = k.fu;
      spec.pinhole.fv = k.fv;
    }
    if (resolution) scale_pinhole(spec.pinhole, resolution->first, resolution->second);
  } else {
    int w = resolution ? resolution->first : spec.omni.width;
    int h = resolution ? resolution->second : spec.omni.height;
    const double scale = static_cast<double>(w) / spec.omni.width;
    if (auto m = c.map_if("mirror")) {
      const camera::MirrorKind kind = mirror_kind(*m, "kind");
      const double d = m->number_in("d_mm", 100, 0, 1e4) / 1000;
      const double four_p = m->number_in("four_p_mm", 19.646, 1e-3, 1e4) / 1000;
      const double focal = m->number_in("focal_px", 1621.6 * w / 640.0, 1, 1e7);
      m->finish();
      spec.omni = camera::from_mirror(kind, d, four_p, focal, w, h, (w - 1) / 2.0, (h - 1) / 2.0);
    } else if (resolution) {
      spec.omni = camera::paper_omni_camera(w, h);
    }
    spec.omni_rig.rim_radius_px =
        c.number_in("rim_radius_px", spec.omni_rig.rim_radius_px * scale, 1, 1e4);
    spec.omni_rig.centre_radius_px =
        c.number_in("centre_radius_px", spec.omni_rig.centre_radius_px * scale, 0, 1e4);
    if (!c.boolean("struts", true)) spec.omni_rig.strut_azimuths_rad.clear();
    if (c.has("convention")) {
      const std::string k = c.text("convention");
      if (k != "vireo" && k != "opencv")
        c.fail("convention", "expected vireo or opencv, got '" + k + "'");
      spec.omni_opencv_convention = k == "opencv";
    }
  }
  parse_effects(c, spec, rig, index);
  c.finish();
}

void parse_cameras(Map c, Scenario& s) {
  s.rig.stereo_baseline_m = c.number_in("stereo_baseline_m", s.rig.stereo_baseline_m, 0.01, 2);
  s.cameras = default_rig(s.rig, s.pantilt);
  for (std::size_t i = 0; i < s.cameras.size(); ++i) {
    if (auto m = c.map_if(s.cameras[i].name)) parse_camera(*m, s.cameras[i], s.cameras, i);
  }
  c.finish();
}

}  // namespace

base::Result<Scenario, std::string> parse_scenario(const std::string& text,
                                                   const std::string& source) {
  try {
    Scenario s = default_scenario();
    Map root(yaml::load_document(text, source), source, "");
    s.name = root.text("name", s.name);
    s.description = root.text("description", "");
    const long seed = root.integer("seed", 1);
    if (seed < 0) root.fail("seed", "must be >= 0");
    s.seed = static_cast<std::uint64_t>(seed);
    s.duration_s = root.number_in("duration_s", s.duration_s, 0.1, 1e6);
    if (auto m = root.map_if("world")) parse_world(*m, s);
    if (auto m = root.map_if("wind")) parse_wind(*m, s);
    if (auto m = root.map_if("vibration")) parse_vibration(*m, s);
    if (auto m = root.map_if("vehicle")) parse_vehicle(*m, s);
    s.hover = {s.start_world_p_m, s.start_yaw_rad, 5.0};
    s.manual.home_world_p_m = s.start_world_p_m;
    s.manual.home_yaw_rad = s.start_yaw_rad;
    if (auto m = root.map_if("pilot")) parse_pilot(*m, s);
    if (auto m = root.map_if("pantilt")) parse_pantilt(*m, s);
    if (auto m = root.map_if("sensors")) parse_sensors(*m, s);
    s.cameras = default_rig(s.rig, s.pantilt);
    if (auto m = root.map_if("cameras")) parse_cameras(*m, s);
    parse_targets(root, s);
    root.finish();
    return s;
  } catch (const yaml::FieldError& e) {
    return std::string(e.what());
  }
}

}  // namespace vireo::sim
