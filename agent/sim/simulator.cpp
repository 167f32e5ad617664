#include "sim/simulator.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

namespace vireo::sim {

using geometry::Pose;
using geometry::Vec3;
using sensor::GpsSample;
using sensor::OnboardSample;
using sensor::PanTiltSample;
using sensor::StateSample;
using sensor::TruthSample;

namespace {

// Seed streams: one per consumer, so adding a consumer never shifts another's numbers.
enum SeedStream : std::uint64_t {
  kWorldSeed = 1,
  kWindSeed,
  kVibrationSeed,
  kImuSeed,
  kOnboardSeed,
  kGpsSeed,
  kPilotSeed,
  kCameraSeedBase = 1000,
};

render::Target to_render(const TargetState& t) {
  render::Target r;
  r.kind =
      t.kind == TargetKind::van ? render::Target::Kind::van : render::Target::Kind::ground_mark;
  r.world_p_m = t.world_p_m;
  r.yaw_rad = t.yaw_rad;
  return r;
}

}  // namespace

std::int64_t event_stamp_ns(const Event& e) {
  return std::visit([](const auto& v) { return v.stamp_ns; }, e);
}

std::int64_t Simulator::stamp_of(double rate_hz, std::uint64_t n) {
  return std::llround(static_cast<double>(n) * 1e9 / rate_hz);
}

Simulator::Simulator(const Scenario& scenario, const SimulatorOptions& options)
    : scenario_(scenario),
      options_(options),
      dt_ns_(std::llround(1e9 / scenario.physics_rate_hz)),
      end_ns_(std::llround(options.duration_s * 1e9)),
      targets_(scenario.targets) {
  const std::uint64_t seed = options.seed;
  render::WorldConfig wc = scenario_.world;
  wc.seed = derive_seed(seed, kWorldSeed);
  omni_.resize(scenario_.cameras.size());
  pinhole_.resize(scenario_.cameras.size());
  if (options_.render) {
    world_ = std::make_shared<render::World>(wc);
    for (std::size_t i = 0; i < scenario_.cameras.size(); ++i) {
      const CameraSpec& c = scenario_.cameras[i];
      if (!c.enabled) continue;
      if (c.model == CameraModel::omni) {
        omni_[i] = std::make_unique<render::OmniRenderer>(c.omni, *world_, c.omni_rig);
      } else {
        pinhole_[i] = std::make_unique<render::PinholeRenderer>(c.pinhole, *world_);
      }
    }
  }

  state_ = hover_state(scenario_.vehicle, scenario_.start_world_p_m, scenario_.start_yaw_rad);
  wind_ = Wind(scenario_.wind, derive_seed(seed, kWindSeed));
  vibration_ = Vibration(scenario_.vibration, derive_seed(seed, kVibrationSeed));
  imu_ = ImuBiases(scenario_.imu, derive_seed(seed, kImuSeed));
  onboard_ = OnboardEstimator(scenario_.onboard, derive_seed(seed, kOnboardSeed));
  gps_ = Gps(scenario_.gps, derive_seed(seed, kGpsSeed));
  pantilt_ = PanTilt(scenario_.pantilt);
  switch (scenario_.pilot) {
    case PilotMode::manual:
      manual_.emplace(scenario_.manual, scenario_.position_loop, derive_seed(seed, kPilotSeed));
      break;
    case PilotMode::waypoints:
      waypoints_.emplace(scenario_.waypoints, scenario_.position_loop, scenario_.start_yaw_rad);
      break;
    case PilotMode::hover:
      hover_.emplace(scenario_.hover, scenario_.position_loop);
      break;
  }

  using K = Stream::Kind;
  streams_.push_back({K::truth, -1, scenario_.truth_rate_hz});
  streams_.push_back({K::onboard, -1, scenario_.onboard.rate_hz});
  streams_.push_back({K::gps, -1, scenario_.gps.rate_hz});
  streams_.push_back({K::pantilt, -1, scenario_.pantilt_rate_hz});
  for (std::size_t i = 0; i < scenario_.cameras.size(); ++i) {
    const CameraSpec& c = scenario_.cameras[i];
    exposure_.emplace_back(c.exposure_variation, c.exposure_tau_s,
                           derive_seed(seed, kCameraSeedBase + 10 * i));
    drop_rng_.emplace_back(derive_seed(seed, kCameraSeedBase + 10 * i + 1));
    auto_exposure_.emplace_back(c.effects.auto_exposure);
    int source = static_cast<int>(i);
    for (std::size_t j = 0; j < i; ++j) {
      if (scenario_.cameras[j].name == c.effects.exposure_from) source = static_cast<int>(j);
    }
    exposure_source_.push_back(source);
    exposure_control_.push_back(1.0);
    cv::Mat vignetting;
    if (options_.render && c.effects.vignetting.model != render::Vignetting::Model::none) {
      vignetting = c.model == CameraModel::omni
                       ? render::vignetting_map(c.omni, c.effects.vignetting)
                       : render::vignetting_map(c.pinhole, c.effects.vignetting);
    }
    vignetting_.push_back(vignetting);
    if (c.enabled) streams_.push_back({K::camera, static_cast<int>(i), c.rate_hz});
  }
  history_.push_back({0, state_, pantilt_.pan_rad(), pantilt_.tilt_rad()});
}

Simulator::~Simulator() = default;

void Simulator::command_pantilt(double pan_cmd, double tilt_cmd) {
  pantilt_.command(pan_cmd, tilt_cmd);
}

void Simulator::command_heading(double yaw_rad) {
  if (std::isfinite(yaw_rad)) heading_cmd_rad_ = geometry::wrap_pi(yaw_rad);
}

void Simulator::release_heading() {
  heading_cmd_rad_.reset();
}

cv::Mat Simulator::mask(int i) const {
  if (i < 0 || i >= static_cast<int>(omni_.size()) || !omni_[i]) return {};
  return omni_[i]->mask();
}

FlightCommand Simulator::pilot_command(double t_s, double dt_s) {
  FlightCommand cmd;
  if (manual_) cmd = manual_->command(state_, t_s, dt_s);
  if (waypoints_) cmd = waypoints_->command(state_, t_s, dt_s);
  if (hover_) cmd = hover_->command(state_, dt_s);
  if (heading_cmd_rad_) {
    const double yaw = state_.euler().yaw_rad;
    cmd.yaw_rate_radps =
        heading_rate(*heading_cmd_rad_, yaw, scenario_.position_loop.heading_gain_per_s,
                     scenario_.flight_controller.max_yaw_rate_radps / 2);
  }
  return cmd;
}

void Simulator::step_physics() {
  const double dt = static_cast<double>(dt_ns_) * 1e-9;
  const double t = static_cast<double>(t_ns_) * 1e-9;
  const FlightCommand cmd = pilot_command(t, dt);
  const ActuatorDemand demand =
      flight_controller(scenario_.vehicle, scenario_.flight_controller, state_, cmd);
  state_ = rk4_step(scenario_.vehicle, state_, demand, wind_.value(), dt);
  wind_.step(dt);
  pantilt_.step(dt);
  imu_.step(dt);
  t_ns_ += dt_ns_;
  // The ground: the skids touch it 0.35 m below the body origin.
  if (state_.world_p_m.z() > -0.35) {
    state_.world_p_m.z() = -0.35;
    state_.world_v_mps.z() = std::min(state_.world_v_mps.z(), 0.0);
  }
  history_.push_back({t_ns_, state_, pantilt_.pan_rad(), pantilt_.tilt_rad()});
  const std::int64_t keep_ns =
      std::llround(scenario_.onboard.latency_s * 1e9) + 4 * dt_ns_ + 100'000'000;
  while (history_.size() > 2 && history_[1].t_ns < t_ns_ - keep_ns) history_.pop_front();
}

Simulator::Snapshot Simulator::interpolate(std::int64_t stamp) const {
  if (stamp <= history_.front().t_ns) return history_.front();
  if (stamp >= history_.back().t_ns) return history_.back();
  // Physics steps are uniform: index directly.
  const std::size_t i = static_cast<std::size_t>((stamp - history_.front().t_ns) / dt_ns_);
  const Snapshot& a = history_[std::min(i, history_.size() - 2)];
  const Snapshot& b = history_[std::min(i, history_.size() - 2) + 1];
  if (stamp == a.t_ns) return a;
  const double f = static_cast<double>(stamp - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  Snapshot s = a;
  s.t_ns = stamp;
  s.state.world_p_m = a.state.world_p_m + f * (b.state.world_p_m - a.state.world_p_m);
  s.state.world_v_mps = a.state.world_v_mps + f * (b.state.world_v_mps - a.state.world_v_mps);
  s.state.world_q_body = a.state.world_q_body.slerp(f, b.state.world_q_body);
  s.state.body_w_radps = a.state.body_w_radps + f * (b.state.body_w_radps - a.state.body_w_radps);
  s.state.thrust_n = a.state.thrust_n + f * (b.state.thrust_n - a.state.thrust_n);
  s.pan_rad = a.pan_rad + f * (b.pan_rad - a.pan_rad);
  s.tilt_rad = a.tilt_rad + f * (b.tilt_rad - a.tilt_rad);
  return s;
}

StateSample Simulator::rigid_sample(const Snapshot& s) const {
  StateSample out;
  out.stamp_ns = s.t_ns;
  out.world_p_m = s.state.world_p_m;
  out.world_q_body = s.state.world_q_body.normalized();
  out.world_v_mps = s.state.world_v_mps;
  out.gyro_bias_radps = imu_.gyro();
  out.accel_bias_mps2 = imu_.accel();
  return out;
}

StateSample Simulator::truth_at(std::int64_t stamp_ns) const {
  const Snapshot s = interpolate(stamp_ns);
  StateSample out = rigid_sample(s);
  out.stamp_ns = stamp_ns;
  const geometry::Quat vib(vibration_.rotation(static_cast<double>(stamp_ns) * 1e-9));
  out.world_q_body = (out.world_q_body * vib).normalized();
  if (out.world_q_body.w() < 0) out.world_q_body.coeffs() *= -1;
  return out;
}

Pose Simulator::world_T_camera(int i, std::int64_t stamp_ns) const {
  const StateSample t = truth_at(stamp_ns);
  Pose world_T_body = Pose::Identity();
  world_T_body.translate(t.world_p_m);
  world_T_body.rotate(t.world_q_body.toRotationMatrix());
  const CameraSpec& c = scenario_.cameras[i];
  if (c.on_pantilt) {
    const Snapshot s = interpolate(stamp_ns);
    return world_T_body * pantilt_body_T_camera(scenario_.pantilt, s.pan_rad, s.tilt_rad);
  }
  return world_T_body * c.body_T_sensor;
}

Pose Simulator::exposure_pose(int i, std::int64_t stamp_ns) const {
  if (stamp_ns <= t_ns_) return world_T_camera(i, stamp_ns);
  Snapshot s = history_.back();
  const double dt = static_cast<double>(stamp_ns - s.t_ns) * 1e-9;
  const Vec3 p = s.state.world_p_m + dt * s.state.world_v_mps;
  const Vec3 turn = dt * s.state.body_w_radps;
  geometry::Quat q = s.state.world_q_body.normalized();
  if (turn.norm() > 0) q = q * geometry::Quat(Eigen::AngleAxisd(turn.norm(), turn.normalized()));
  const geometry::Quat vib(vibration_.rotation(static_cast<double>(stamp_ns) * 1e-9));
  q = (q * vib).normalized();
  Pose world_T_body = Pose::Identity();
  world_T_body.translate(p);
  world_T_body.rotate(q.toRotationMatrix());
  const CameraSpec& c = scenario_.cameras[i];
  if (c.on_pantilt) {
    return world_T_body * pantilt_body_T_camera(scenario_.pantilt, s.pan_rad, s.tilt_rad);
  }
  return world_T_body * c.body_T_sensor;
}

void Simulator::set_camera_effects(const CameraSpec& spec, int i, std::int64_t stamp,
                                   std::uint64_t n, render::RenderState& rs) {
  const CameraEffects& fx = spec.effects;
  const int src = exposure_source_[i];
  if (src == i) {
    const double t = static_cast<double>(stamp) * 1e-9;
    exposure_control_[i] =
        auto_exposure_[i].exposure() *
        swing_gain(fx.swing, derive_seed(options_.seed, kCameraSeedBase + 10 * i + 3), n, t);
  }
  rs.exposure = rs.exposure * exposure_control_[src] * fx.gain;
  rs.vignetting = vignetting_[i];
  rs.shot_noise_gain = fx.shot_noise_gain;
  rs.offset = fx.offset;
  rs.jpeg_quality = fx.jpeg_quality;
  if (fx.exposure_s > 0) {
    // Motion blur: the exposure is centred on the stamp; N sub-frames at the middles of N equal
    // slices, N from the largest image motion between its start and end (spacing <= 0.5 px).
    const auto at = [&](double f) {
      Pose p = exposure_pose(i, stamp + std::llround(f * fx.exposure_s * 1e9));
      if (p.translation().z() > -0.02) p.translation().z() = -0.02;
      return p;
    };
    const Pose a = at(-0.5), b = at(0.5);
    const double motion_px = spec.model == CameraModel::omni
                                 ? image_motion_px(spec.omni, spec.omni_rig.centre_radius_px,
                                                   spec.omni_rig.rim_radius_px, a, b)
                                 : image_motion_px(spec.pinhole, a, b);
    const int count = motion_blur_samples(motion_px);
    if (count >= 2) {
      for (int k = 0; k < count; ++k)
        rs.exposure_world_T_camera.push_back(at((k + 0.5) / count - 0.5));
    }
  }
}

std::vector<TargetState> Simulator::targets_at(std::int64_t stamp_ns) const {
  return targets_.at(static_cast<double>(stamp_ns) * 1e-9);
}

Event Simulator::make(Stream& st) {
  const std::int64_t stamp = st.next_ns;
  switch (st.kind) {
    case Stream::Kind::truth:
      return TruthSample{truth_at(stamp)};
    case Stream::Kind::onboard: {
      const std::int64_t delayed = stamp - std::llround(scenario_.onboard.latency_s * 1e9);
      StateSample truth = rigid_sample(interpolate(std::max<std::int64_t>(delayed, 0)));
      const double dt = static_cast<double>(stamp - last_onboard_ns_) * 1e-9;
      last_onboard_ns_ = stamp;
      return OnboardSample{onboard_.estimate(truth, imu_, stamp, dt)};
    }
    case Stream::Kind::gps: {
      StateSample truth = rigid_sample(interpolate(stamp));
      truth.stamp_ns = stamp;
      const double dt = static_cast<double>(stamp - last_gps_ns_) * 1e-9;
      last_gps_ns_ = stamp;
      return gps_.measure(truth, dt);
    }
    case Stream::Kind::pantilt: {
      const Snapshot s = interpolate(stamp);
      PanTiltSample p = pantilt_.sample(stamp);
      p.pan_rad = s.pan_rad;
      p.tilt_rad = s.tilt_rad;
      return p;
    }
    case Stream::Kind::camera:
      break;
  }
  const int i = st.camera_index;
  const CameraSpec& spec = scenario_.cameras[i];
  CameraFrame f;
  f.camera = spec.name;
  f.camera_index = i;
  f.stamp_ns = stamp;
  f.sequence = st.n;
  f.world_T_camera = world_T_camera(i, stamp);
  const double exposure = std::clamp(1.0 + exposure_[i].step(1.0 / spec.rate_hz), 0.5, 1.5);
  if (options_.render) {
    render::RenderState rs;
    rs.world_T_camera = f.world_T_camera;
    // The renderers need the camera above the ground; a crashed vehicle sees the grass.
    if (rs.world_T_camera.translation().z() > -0.02) rs.world_T_camera.translation().z() = -0.02;
    for (const TargetState& t : targets_at(stamp)) rs.targets.push_back(to_render(t));
    rs.exposure = exposure;
    rs.noise_seed = derive_seed(derive_seed(options_.seed, kCameraSeedBase + 10 * i + 2), st.n);
    rs.noise_sigma = spec.noise_sigma;
    rs.blur_sigma_px = spec.blur_sigma_px;
    set_camera_effects(spec, i, stamp, st.n, rs);
    if (omni_[i]) {
      f.image = omni_[i]->render(rs);
    } else if (pinhole_[i]) {
      f.image = pinhole_[i]->render(rs);
    }
    if (spec.effects.auto_exposure.enabled && !f.image.empty()) {
      const cv::Scalar m = omni_[i] ? cv::mean(f.image, omni_[i]->mask()) : cv::mean(f.image);
      auto_exposure_[i].measured((m[0] + m[1] + m[2]) / 3);
    }
  }
  return f;
}

std::optional<Event> Simulator::next() {
  for (;;) {
    Stream* best = nullptr;
    for (Stream& s : streams_) {
      if (!best || s.next_ns < best->next_ns) best = &s;
    }
    if (!best) return std::nullopt;
    if (end_ns_ > 0 && best->next_ns >= end_ns_) return std::nullopt;
    while (t_ns_ < best->next_ns) step_physics();
    bool dropped = false;
    if (best->kind == Stream::Kind::camera) {
      const CameraSpec& spec = scenario_.cameras[best->camera_index];
      dropped = drop_rng_[best->camera_index].uniform() < spec.drop_probability;
    }
    std::optional<Event> e;
    if (!dropped) e = make(*best);
    ++best->n;
    best->next_ns = stamp_of(best->rate_hz, best->n);
    if (e) return e;
  }
}

}  // namespace vireo::sim
