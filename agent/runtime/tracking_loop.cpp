#include "runtime/tracking_loop.h"

#include <algorithm>
#include <cmath>

namespace vireo::runtime {
namespace {

constexpr const char* kHeader =
    "timestamp_ns,u_px,v_px,err_u_px,err_v_px,valid,pan_cmd,tilt_cmd,heading_cmd_rad,state,"
    "features,match_score,pan_move_cnt,tilt_move_cnt,heading_change_rad,heading_engaged,box_w_px,"
    "box_h_px";

std::uint8_t state_code(tracking::TrackState s) {
  switch (s) {
    case tracking::TrackState::idle:
      return 0;
    case tracking::TrackState::tracking:
      return 1;
    case tracking::TrackState::coasting:
      return 2;
    case tracking::TrackState::lost:
      return 3;
  }
  return 0;
}

// Rule firing strengths of one controller at these inputs, x 255 (for the tuner's live view).
std::vector<std::uint8_t> firing(const fuzzy::Controller& c, double err, double derr) {
  const double in[2] = {err, derr};
  const fuzzy::Trace t = c.trace(in);
  std::vector<std::uint8_t> out;
  for (std::size_t k = 0; k < t.rule_degrees.size() && k < 64; ++k) {
    out.push_back(
        static_cast<std::uint8_t>(std::lround(std::clamp(t.rule_degrees[k], 0.0, 1.0) * 255)));
  }
  return out;
}

// A frame the loop dropped under load is not in the ring, but the operator may have picked its
// thumbnail; the nearest frame the loop kept, up to two frame periods away, stands in for it.
tracking::TrackerConfig tracker_config(const sensor::CameraInfo& camera) {
  tracking::TrackerConfig cfg;
  if (camera.rate_hz > 0) {
    cfg.stamp_tolerance_ns = std::max(
        cfg.stamp_tolerance_ns, static_cast<std::int64_t>(std::llround(2e9 / camera.rate_hz)));
  }
  return cfg;
}

}  // namespace

base::Result<std::unique_ptr<TrackingLoop>, std::string> TrackingLoop::create(
    const sensor::CameraInfo& camera, const control::ControllerSet& controllers,
    sensor::Actuators* actuators, TrackingLoopConfig config, Publish publish, Log log) {
  std::unique_ptr<TrackingLoop> loop(new TrackingLoop(
      camera, controllers, actuators, std::move(config), std::move(publish), std::move(log)));
  if (!loop->servo_config_) {
    loop->log_("tracking " + camera.name +
               " without servoing (no platform or heading commands): " + loop->no_servo_reason_);
  }
  if (loop->config_.estimates_dir) {
    auto csv = CsvFile::create(*loop->config_.estimates_dir, "tracking.csv", kHeader);
    if (!csv) return "--estimates: " + csv.error();
    loop->csv_ = std::move(*csv);
  }
  return loop;
}

TrackingLoop::TrackingLoop(const sensor::CameraInfo& camera,
                           const control::ControllerSet& controllers, sensor::Actuators* actuators,
                           TrackingLoopConfig config, Publish publish, Log log)
    : camera_(camera),
      controllers_(controllers),
      actuators_(actuators),
      config_(std::move(config)),
      publish_(std::move(publish)),
      log_(std::move(log)),
      tracker_(tracker_config(camera)),
      heading_enabled_(config_.heading_control),
      worker_(std::make_unique<LoopWorker>("tracking", camera.rate_hz > 0 ? 1 / camera.rate_hz : 1,
                                           config_.lockstep)) {
  auto geometry = servo_config(camera_);
  if (geometry) {
    servo_config_ = *geometry;
  } else {
    no_servo_reason_ = geometry.error();
  }
}

TrackingLoop::~TrackingLoop() {
  worker_.reset();  // finishes the frame in hand before the state goes
  if (actuators_ && heading_commanded_) actuators_->release_heading();
}

std::string TrackingLoop::error() const {
  return csv_ ? csv_->error() : std::string();
}

void TrackingLoop::on_onboard(const sensor::OnboardSample& s) {
  vehicle_yaw_rad_ = geometry::euler_from_rotation(s.world_q_body.toRotationMatrix()).yaw_rad;
}

void TrackingLoop::on_pantilt(const sensor::PanTiltSample& s) {
  pantilt_cmd_[0] = s.pan_cmd;
  pantilt_cmd_[1] = s.tilt_cmd;
  pantilt_reported_ = true;
}

void TrackingLoop::on_frame(const sensor::Frame& frame) {
  if (frame.image.empty()) return;
  // What the loop needs from the source is captured now, so a lock-step run reads the same
  // values whatever the threads do.
  const double yaw = vehicle_yaw_rad_;
  const double pan = pantilt_cmd_[0], tilt = pantilt_cmd_[1];
  // The platform's report at this frame, for the servoing's latency compensation: only where
  // our commands move the platform (a recorded flight's platform did what its pilot did).
  const bool reported = pantilt_reported_ && actuators_ != nullptr && config_.latency_compensation;
  if (first_stamp_ns_ < 0) first_stamp_ns_ = frame.stamp_ns;
  bool scripted = false;
  if (config_.select && !scripted_done_ &&
      static_cast<double>(frame.stamp_ns - first_stamp_ns_) * 1e-9 >= config_.select->at_s) {
    scripted = scripted_done_ = true;
  }
  worker_->submit([this, frame, yaw, pan, tilt, reported, scripted] {
    {
      std::lock_guard lock(mutex_);
      ring_.push(frame.image, frame.stamp_ns, frame.sequence);
      // A scripted selection on this frame starts the servoing from where the platform is now,
      // not from the previous frame's commands (none before the first frame).
      last_pantilt_cmd_[0] = pan;
      last_pantilt_cmd_[1] = tilt;
    }
    if (scripted) {
      const ScriptedSelect& s = *config_.select;
      const std::string why = apply_selection(cv::Rect2d(s.x_px, s.y_px, s.width_px, s.height_px),
                                              frame.sequence, frame.stamp_ns);
      log_(why.empty() ? "--select: template taken at " + std::to_string(s.at_s) + " s"
                       : "--select: " + why);
      if (config_.on_scripted) config_.on_scripted(s, frame, why);
    }
    process(frame, yaw, pan, tilt, reported);
  });
  if (config_.lockstep) worker_->wait_idle();
}

std::string TrackingLoop::apply_selection(const cv::Rect2d& box,
                                          std::optional<std::uint64_t> frame_id,
                                          std::int64_t stamp_ns, std::uint64_t* used_frame_id) {
  std::lock_guard lock(mutex_);
  if (ring_.empty()) return "select_template: no frame of " + camera_.name + " yet";
  const tracking::Selection sel = frame_id && ring_.find_id(*frame_id)
                                      ? tracker_.select(ring_, box, *frame_id)
                                      : tracker_.select_at_stamp(ring_, box, stamp_ns);
  if (!sel.accepted) return "select_template: " + sel.reason;
  if (used_frame_id) *used_frame_id = sel.template_frame_id;
  // Without a platform (said once at start) the target is tracked and reported, not servoed.
  if (!servo_config_) return {};
  control::ServoConfig cfg = *servo_config_;
  cfg.heading_enabled = heading_enabled_;
  servo_ = std::make_unique<control::Servoing>(controllers_, cfg, last_pantilt_cmd_[0],
                                               last_pantilt_cmd_[1]);
  return {};
}

std::string TrackingLoop::select(const protocol::SelectTemplate& s) {
  if (s.camera != camera_.name) {
    return "select_template: camera '" + s.camera + "' is not the tracking camera (" +
           camera_.name + ")";
  }
  const double v[4] = {s.x_px, s.y_px, s.width_px, s.height_px};
  for (double x : v) {
    if (!std::isfinite(x)) return "select_template: box is not finite";
  }
  std::uint64_t used = s.frame_sequence;
  const std::string why = apply_selection(cv::Rect2d(s.x_px, s.y_px, s.width_px, s.height_px),
                                          s.frame_sequence, s.stamp_ns, &used);
  if (why.empty()) {
    std::string msg = "template selected on " + s.camera + " frame " + std::to_string(used);
    if (used != s.frame_sequence) {
      msg += " (frame " + std::to_string(s.frame_sequence) + " was dropped by the loop)";
    }
    log_(msg + ": " + std::to_string(static_cast<int>(s.width_px)) + "x" +
         std::to_string(static_cast<int>(s.height_px)) + " px");
  }
  return why;
}

std::string TrackingLoop::release() {
  std::lock_guard lock(mutex_);
  if (tracker_.state() == tracking::TrackState::idle) return "release_template: no template";
  tracker_.release();
  servo_.reset();
  if (actuators_ && heading_commanded_) actuators_->release_heading();
  heading_commanded_ = false;
  log_("template released");
  return {};
}

void TrackingLoop::set_heading_control(bool on) {
  std::lock_guard lock(mutex_);
  heading_enabled_ = on;
  if (servo_) servo_->set_heading_enabled(on);
  log_(std::string("heading control ") + (on ? "on" : "off"));
}

void TrackingLoop::process(const sensor::Frame& frame, double vehicle_yaw_rad, double pan_cmd,
                           double tilt_cmd, bool cmd_reported) {
  std::lock_guard lock(mutex_);
  last_pantilt_cmd_[0] = pan_cmd;
  last_pantilt_cmd_[1] = tilt_cmd;
  const tracking::TrackResult r = tracker_.track(ring_.newest());
  control::ServoTick t;
  if (servo_) {
    std::optional<std::pair<double, double>> target;
    if (r.valid()) target = std::make_pair(r.centre_px.x, r.centre_px.y);
    std::optional<std::pair<double, double>> frame_cmd;
    if (cmd_reported) frame_cmd = std::make_pair(pan_cmd, tilt_cmd);
    t = servo_->tick(target, vehicle_yaw_rad, frame_cmd);
    if (actuators_) {
      actuators_->command_pantilt(t.pan_cmd, t.tilt_cmd);
      if (t.heading_cmd_rad) {
        actuators_->command_heading(*t.heading_cmd_rad);
        heading_commanded_ = true;
      } else if (heading_commanded_) {
        actuators_->release_heading();
        heading_commanded_ = false;
      }
    }
  } else {
    t.pan_cmd = pan_cmd;
    t.tilt_cmd = tilt_cmd;
  }
  row(frame, r, t);
  if (config_.observe) config_.observe(frame, r, t);
  if (!publish_) return;
  protocol::TrackingState m;
  m.stamp_ns = frame.stamp_ns;
  m.frame_sequence = frame.sequence;
  m.state = state_code(r.state);
  m.u_px = static_cast<float>(r.centre_px.x);
  m.v_px = static_cast<float>(r.centre_px.y);
  m.box_x_px = static_cast<float>(r.box_px.x);
  m.box_y_px = static_cast<float>(r.box_px.y);
  m.box_width_px = static_cast<float>(r.box_px.width);
  m.box_height_px = static_cast<float>(r.box_px.height);
  m.features = static_cast<std::uint16_t>(std::max(0, r.features));
  m.match_score = static_cast<float>(r.match_score);
  m.reason = r.reason.substr(0, 64);
  m.err_u_px = static_cast<float>(t.err_u_px);
  m.err_v_px = static_cast<float>(t.err_v_px);
  m.derr_u_px = static_cast<float>(t.derr_u_px);
  m.derr_v_px = static_cast<float>(t.derr_v_px);
  m.bearing_u_px = static_cast<float>(t.bearing_u_px);
  m.pan_move_cnt = static_cast<float>(t.pan_move_cnt);
  m.tilt_move_cnt = static_cast<float>(t.tilt_move_cnt);
  m.heading_change_rad = static_cast<float>(t.heading_change_rad);
  m.pan_cmd = static_cast<float>(t.pan_cmd);
  m.tilt_cmd = static_cast<float>(t.tilt_cmd);
  m.heading_enabled = heading_enabled_;
  m.heading_engaged = t.heading_engaged;
  m.heading_cmd_rad = static_cast<float>(t.heading_cmd_rad.value_or(0));
  if (t.target) {
    m.pan_rules = firing(*controllers_.snapshot("pan"), t.err_u_px, t.derr_u_px);
    m.tilt_rules = firing(*controllers_.snapshot("tilt"), t.err_v_px, t.derr_v_px);
    if (t.heading_engaged) {
      // The heading controller's own inputs (servoing.cpp): the bearing, not the image error.
      m.heading_rules = firing(*controllers_.snapshot("heading"), t.bearing_u_px, t.derr_u_px);
    }
  }
  publish_(m);
}

void TrackingLoop::row(const sensor::Frame& f, const tracking::TrackResult& r,
                       const control::ServoTick& t) {
  if (!csv_) return;
  const bool valid = r.valid();
  const double nan = std::nan("");
  std::string line = std::to_string(f.stamp_ns);
  // Appending piece by piece (not "," + string): GCC 12 warns falsely on the temporaries.
  auto add = [&line](const std::string& field) {
    line += ',';
    line += field;
  };
  for (double v : {valid ? r.centre_px.x : nan, valid ? r.centre_px.y : nan,
                   t.target ? t.err_u_px : nan, t.target ? t.err_v_px : nan}) {
    add(csv_number(v));
  }
  add(valid ? "1" : "0");
  // No platform: no servo commands to report, not made-up ones.
  const bool platform = servo_config_.has_value();
  for (double v :
       {platform ? t.pan_cmd : nan, platform ? t.tilt_cmd : nan, t.heading_cmd_rad.value_or(nan)}) {
    add(csv_number(v));
  }
  add(tracking::to_string(r.state));
  add(std::to_string(r.features));
  add(csv_number(r.match_score));
  for (double v : {t.pan_move_cnt, t.tilt_move_cnt, t.heading_change_rad}) add(csv_number(v));
  add(t.heading_engaged ? "1" : "0");
  // The tracked box's size (its centre is u, v): for overlap scores against a benchmark's boxes.
  for (double v : {valid ? r.box_px.width : nan, valid ? r.box_px.height : nan}) add(csv_number(v));
  csv_->write(line);
}

}  // namespace vireo::runtime
