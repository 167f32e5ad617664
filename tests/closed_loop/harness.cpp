#include "closed_loop/harness.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <fstream>
#include <iomanip>
#include <memory>
#include <mutex>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "control/controller_set.h"
#include "geometry/frames.h"
#include "runtime/tracking_loop.h"
#include "sim/simulator.h"
#include "sim/source.h"

namespace vireo::closed_loop {
namespace {

// Target extents (agent/render/targets.cpp): the mark is a 1.2 m pad, the van 5 x 2 x 2 m.
constexpr double kMarkHalf_m = 0.6;
constexpr double kVanHalfLength_m = 2.5, kVanHalfWidth_m = 1.0, kVanHeight_m = 2.0;

cv::Rect2d grown(const cv::Rect2d& b, double scale, double min_px) {
  const double w = std::max(b.width * scale, min_px), h = std::max(b.height * scale, min_px);
  return {b.x + b.width / 2 - w / 2, b.y + b.height / 2 - h / 2, w, h};
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Sign reversals of a sequence of moves, counting only non-negligible ones.
class Reversals {
 public:
  void add(double x) {
    ++n_;
    if (std::abs(x) < ServoStats::kNegligibleCnt) return;
    const int sign = x > 0 ? 1 : -1;
    if (last_ != 0 && sign != last_) ++reversals_;
    last_ = sign;
  }
  double share() const { return n_ > 0 ? static_cast<double>(reversals_) / n_ : 0; }

 private:
  int n_ = 0, reversals_ = 0, last_ = 0;
};

// Servo statistics over consecutive frames (`frames[i]` and its predecessor both counted).
struct ServoAccumulator {
  Reversals move, cmd;
  double travel = 0, sq = 0;
  int n = 0;
  void add(double move_cnt, double cmd_change_cnt) {
    move.add(move_cnt);
    cmd.add(cmd_change_cnt);
    travel += std::abs(cmd_change_cnt);
    sq += move_cnt * move_cnt;
    ++n;
  }
  ServoStats stats(double duration_s) const {
    ServoStats s;
    s.move_sign_changes = move.share();
    s.cmd_sign_changes = cmd.share();
    s.travel_cnt_per_s = duration_s > 0 ? travel / duration_s : 0;
    s.move_rms_cnt = n > 0 ? std::sqrt(sq / n) : 0;
    return s;
  }
};

// The platform's commands on their way. The loop's commands of one frame reach the simulator
// `delay_frames` frames later (a loaded computer); 0 passes them on before the next frame, as
// the agent's lock-step does.
class DelayedActuators : public sensor::Actuators {
 public:
  DelayedActuators(sensor::Actuators& platform, int delay_frames)
      : platform_(platform), delay_frames_(std::max(0, delay_frames)) {}

  void command_pantilt(double pan_cmd, double tilt_cmd) override {
    std::lock_guard lock(mutex_);
    frame_.pantilt = {pan_cmd, tilt_cmd};
  }
  void command_heading(double yaw_rad) override {
    std::lock_guard lock(mutex_);
    frame_.heading = std::optional<double>(yaw_rad);
  }
  void release_heading() override {
    std::lock_guard lock(mutex_);
    frame_.heading = std::optional<double>();
  }

  /// After each frame: its commands join the queue, and those due go to the platform.
  void end_frame() {
    std::lock_guard lock(mutex_);
    queue_.push_back(frame_);
    frame_ = {};
    if (static_cast<int>(queue_.size()) <= delay_frames_) return;
    const Commands& due = queue_.front();
    if (due.pantilt) platform_.command_pantilt(due.pantilt->first, due.pantilt->second);
    if (due.heading) {
      if (*due.heading) {
        platform_.command_heading(**due.heading);
      } else {
        platform_.release_heading();
      }
    }
    queue_.pop_front();
  }

 private:
  struct Commands {
    std::optional<std::pair<double, double>> pantilt;
    std::optional<std::optional<double>> heading;  ///< set: hold (value) or release (nullopt)
  };
  sensor::Actuators& platform_;
  int delay_frames_;
  std::mutex mutex_;
  Commands frame_;
  std::deque<Commands> queue_;
};

}  // namespace

std::optional<TrueProjection> true_projection(const sim::TargetState& t,
                                              const camera::PinholeCamera& cam,
                                              const geometry::Pose& world_T_camera) {
  const bool van = t.kind == sim::TargetKind::van;
  const double hl = van ? kVanHalfLength_m : kMarkHalf_m, hw = van ? kVanHalfWidth_m : kMarkHalf_m;
  const double h = van ? kVanHeight_m : 0.0;
  const geometry::Pose camera_T_world = world_T_camera.inverse();
  const auto c = cam.project(camera_T_world * (t.world_p_m + geometry::Vec3(0, 0, -h / 2)));
  if (!c) return std::nullopt;
  TrueProjection p;
  p.centre_px = {c->x(), c->y()};
  const double cy = std::cos(t.yaw_rad), sy = std::sin(t.yaw_rad);
  double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
  for (int k = 0; k < 8; ++k) {
    const double a = (k & 1 ? 1 : -1) * hl, b = (k & 2 ? 1 : -1) * hw;
    const geometry::Vec3 w =
        t.world_p_m + geometry::Vec3(a * cy - b * sy, a * sy + b * cy, k & 4 ? -h : 0.0);
    const auto q = cam.project(camera_T_world * w);
    if (!q) return std::nullopt;
    u0 = std::min(u0, q->x());
    v0 = std::min(v0, q->y());
    u1 = std::max(u1, q->x());
    v1 = std::max(v1, q->y());
  }
  p.box_px = {u0, v0, u1 - u0 + 1, v1 - v0 + 1};
  return p;
}

AxisStats axis_stats(const std::vector<double>& v) {
  AxisStats s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0, sq = 0;
  for (double x : v) {
    sum += x;
    sq += x * x;
    s.max_abs = std::max(s.max_abs, std::abs(x));
  }
  s.mean = sum / s.n;
  s.rms = std::sqrt(sq / s.n);
  s.std = std::sqrt(std::max(0.0, sq / s.n - s.mean * s.mean));
  return s;
}

Metrics measure(const std::vector<FrameRecord>& frames, double from_s, double to_s) {
  Metrics m;
  std::vector<double> u, v, tu, tv, du, dv;
  double sq = 0, run_start = -1, tracked = 0, held = 0, heading = 0;
  double dt = frames.size() > 1 ? frames[1].t_s - frames[0].t_s : 1.0 / 30;
  ServoAccumulator pan, tilt;
  const FrameRecord* prev = nullptr;  // the previous frame counted
  for (const FrameRecord& f : frames) {
    if (f.t_s < from_s || f.t_s >= to_s) continue;
    if (!m.lock_s && f.selected && f.state == tracking::TrackState::tracking) m.lock_s = f.t_s;
    if (!m.lock_s || !f.selected) {
      run_start = -1;
      prev = nullptr;
      continue;
    }
    if (prev) {
      pan.add(f.tick.pan_move_cnt, f.tick.pan_cmd - prev->tick.pan_cmd);
      tilt.add(f.tick.tilt_move_cnt, f.tick.tilt_cmd - prev->tick.tilt_cmd);
    }
    prev = &f;
    ++held;
    if (f.tick.heading_engaged) ++heading;
    if (f.truth_valid) {
      u.push_back(f.err_u_px);
      v.push_back(f.err_v_px);
      const double r2 = f.err_u_px * f.err_u_px + f.err_v_px * f.err_v_px;
      sq += r2;
      m.max_px = std::max(m.max_px, std::sqrt(r2));
    }
    if (f.state == tracking::TrackState::tracking) {
      ++tracked;
      run_start = -1;
      tu.push_back(f.trk_err_u_px);
      tv.push_back(f.trk_err_v_px);
      if (f.truth_valid) {
        du.push_back(f.trk_u_px - f.true_u_px);
        dv.push_back(f.trk_v_px - f.true_v_px);
      }
    } else {
      if (run_start < 0) run_start = f.t_s;
      const double len = f.t_s - run_start + dt;
      if (len > m.longest_untracked_s) {
        m.longest_untracked_s = len;
        m.first_untracked_s = run_start;
      }
    }
  }
  m.u = axis_stats(u);
  m.v = axis_stats(v);
  m.trk_u = axis_stats(tu);
  m.trk_v = axis_stats(tv);
  m.drift_u = axis_stats(du);
  m.drift_v = axis_stats(dv);
  if (!u.empty()) m.rms_px = std::sqrt(sq / static_cast<double>(u.size()));
  if (held > 0) {
    m.tracked_fraction = tracked / held;
    m.heading_engaged_fraction = heading / held;
  }
  m.pan = pan.stats(pan.n * dt);
  m.tilt = tilt.stats(tilt.n * dt);
  return m;
}

bool heading_by_default(const sim::Scenario& scenario) {
  return scenario.pilot == sim::PilotMode::manual;
}

namespace {

// What is true at a tracking frame: the time since the first frame, the platform's angles, the
// vehicle's heading and the target's projection (the simulator is still at this frame).
FrameRecord truth_at_frame(const sim::Simulator& sim, int track, const camera::PinholeCamera& cam,
                           const sensor::Frame& f, double t_s, double pan_rad, double tilt_rad,
                           std::optional<TrueProjection>& truth) {
  FrameRecord rec;
  rec.t_s = t_s;
  rec.pan_rad = pan_rad;
  rec.tilt_rad = tilt_rad;
  rec.yaw_rad =
      geometry::euler_from_rotation(sim.truth_at(f.stamp_ns).world_q_body.toRotationMatrix())
          .yaw_rad;
  truth = true_projection(sim.targets_at(f.stamp_ns).front(), cam,
                          sim.world_T_camera(track, f.stamp_ns));
  if (truth) {
    rec.truth_valid = true;
    rec.true_u_px = truth->centre_px.x;
    rec.true_v_px = truth->centre_px.y;
    rec.err_u_px = rec.true_u_px - cam.width / 2.0;
    rec.err_v_px = rec.true_v_px - cam.height / 2.0;
  }
  return rec;
}

// The scripted operator: selections (a box around the true projection) and the release, sent
// between frames through the loop's command interface, as the ground station's arrive.
class Operator {
 public:
  Operator(const RunConfig& config, runtime::TrackingLoop& loop) : config_(config), loop_(loop) {}

  /// After frame `f` (at t_s): "" or why the run cannot go on (the first selection refused).
  std::string after_frame(double t_s, const std::optional<TrueProjection>& truth,
                          const sensor::Frame& f, std::string& selection) {
    if (!selected_ && t_s >= config_.select_at_s) {
      selected_ = true;
      selection = truth ? select(*truth, f) : "no truth at the selection";
      if (selection != "accepted") return "selection at " + std::to_string(t_s) + " s " + selection;
    }
    if (config_.release_at_s && !released_ && t_s >= *config_.release_at_s) {
      released_ = true;
      loop_.release();
    }
    if (config_.reselect_at_s && released_ && !reselected_ && t_s >= *config_.reselect_at_s &&
        truth) {
      reselected_ = true;
      select(*truth, f);
    }
    return {};
  }

 private:
  std::string select(const TrueProjection& p, const sensor::Frame& f) {
    protocol::SelectTemplate msg;
    msg.camera = loop_.camera();
    msg.frame_sequence = f.sequence;
    msg.stamp_ns = f.stamp_ns;
    const cv::Rect2d box = grown(p.box_px, config_.box_scale, config_.min_box_px);
    msg.x_px = static_cast<float>(box.x);
    msg.y_px = static_cast<float>(box.y);
    msg.width_px = static_cast<float>(box.width);
    msg.height_px = static_cast<float>(box.height);
    const std::string why = loop_.select(msg);
    return why.empty() ? std::string("accepted") : "rejected: " + why;
  }

  const RunConfig& config_;
  runtime::TrackingLoop& loop_;
  bool selected_ = false, released_ = false, reselected_ = false;
};

}  // namespace

RunResult run(const sim::Scenario& scenario, const RunConfig& config) {
  RunResult out;
  out.scenario = scenario.name;
  sim::Scenario sc = scenario;
  int track = -1;  // into sc.cameras (the simulator's index)
  for (std::size_t i = 0; i < sc.cameras.size(); ++i) {
    sc.cameras[i].enabled = sc.cameras[i].name == "cam_track";  // render only that one
    if (sc.cameras[i].enabled) track = static_cast<int>(i);
  }
  if (track < 0) {
    out.error = "scenario " + sc.name + " has no cam_track";
    return out;
  }
  if (sc.targets.empty()) {
    out.error = "scenario " + sc.name + " has no target";
    return out;
  }
  std::map<std::string, std::string> texts = config.controller_json;
  for (auto name : control::kSlotNames) {
    const std::string slot(name);
    if (!texts.count(slot)) texts[slot] = read_text(config.controllers_dir / (slot + ".json"));
  }
  auto controllers = control::ControllerSet::create(texts);
  if (!controllers.ok()) {
    out.error = "controllers: " + controllers.error();
    return out;
  }
  sim::SimulatorOptions options;
  options.seed = config.seed ? config.seed : sc.seed;
  options.duration_s = config.duration_s;
  sim::SimulatorSource source(sc, options);
  const sensor::CameraInfo& info = source.cameras().front();  // the only one enabled
  const camera::PinholeCamera& cam = sc.cameras[static_cast<std::size_t>(track)].pinhole;
  DelayedActuators actuators(*source.actuators(), config.latency_frames);

  // The agent's tracking loop as vireo-agent makes it for this camera, in lock-step; the
  // harness only plays the operator and watches.
  FrameRecord rec;
  runtime::TrackingLoopConfig loop_config;
  loop_config.lockstep = true;
  loop_config.heading_control = config.heading_enabled;
  loop_config.latency_compensation = config.compensate_latency;
  loop_config.observe = [&rec](const sensor::Frame&, const tracking::TrackResult& r,
                               const control::ServoTick& t) {
    rec.state = r.state;
    rec.selected = r.state != tracking::TrackState::idle;
    rec.features = r.features;
    rec.match_score = r.match_score;
    rec.tick = t;
    if (r.valid()) {
      rec.trk_u_px = r.centre_px.x;
      rec.trk_v_px = r.centre_px.y;
    }
  };
  auto loop = runtime::TrackingLoop::create(info, **controllers, &actuators, std::move(loop_config),
                                            nullptr, [](const std::string&) {});
  if (!loop.ok()) {
    out.error = "tracking loop: " + loop.error();
    return out;
  }
  runtime::TrackingLoop& tracking_loop = **loop;
  if (!tracking_loop.servoing()) {
    out.error = "cam_track is not servoed: " + tracking_loop.no_servo_reason();
    return out;
  }

  Operator op(config, tracking_loop);
  std::int64_t first_ns = -1;
  double pan_rad = 0, tilt_rad = 0;
  while (auto e = source.next()) {
    if (const auto* o = std::get_if<sensor::OnboardSample>(&*e)) {
      tracking_loop.on_onboard(*o);
      continue;
    }
    if (const auto* p = std::get_if<sensor::PanTiltSample>(&*e)) {
      tracking_loop.on_pantilt(*p);
      pan_rad = p->pan_rad;
      tilt_rad = p->tilt_rad;
      continue;
    }
    auto* f = std::get_if<sensor::Frame>(&*e);
    if (!f || f->image.empty()) continue;
    if (first_ns < 0) first_ns = f->stamp_ns;
    const double t_s = static_cast<double>(f->stamp_ns - first_ns) * 1e-9;
    std::optional<TrueProjection> truth;
    rec = truth_at_frame(source.simulator(), track, cam, *f, t_s, pan_rad, tilt_rad, truth);
    if (config.occlude_s && truth && t_s >= config.occlude_s->first &&
        t_s < config.occlude_s->second) {
      cv::rectangle(f->image, grown(truth->box_px, 2.0, 48), cv::Scalar(110, 120, 115), cv::FILLED);
    }
    tracking_loop.on_frame(*f);  // lock-step: tracked, servoed and observed on return
    if (rec.state == tracking::TrackState::tracking) {
      rec.trk_err_u_px = rec.trk_u_px - cam.width / 2.0;
      rec.trk_err_v_px = rec.trk_v_px - cam.height / 2.0;
    }
    out.frames.push_back(rec);
    out.error = op.after_frame(t_s, truth, *f, out.selection);
    if (!out.error.empty()) return out;
    actuators.end_frame();
  }
  out.metrics = measure(out.frames);
  return out;
}

std::string table(const RunResult& r) {
  const Metrics& m = r.metrics;
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  auto row = [&s](const char* name, const AxisStats& a) {
    s << "| " << name << " | " << a.mean << " | " << a.std << " | " << a.rms << " | " << a.max_abs
      << " |\n";
  };
  s << "| " << r.scenario << " (px) | mean | std | RMS | max abs |\n|---|---|---|---|---|\n";
  row("err_u (true)", m.u);
  row("err_v (true)", m.v);
  row("err_u (tracker)", m.trk_u);
  row("err_v (tracker)", m.trk_v);
  row("tracker - truth, u", m.drift_u);
  row("tracker - truth, v", m.drift_v);
  s << "\nlock at " << (m.lock_s ? *m.lock_s : -1.0) << " s; true error after lock: RMS "
    << m.rms_px << " px, max " << m.max_px << " px; tracked " << 100 * m.tracked_fraction
    << " %; longest stretch not tracking " << m.longest_untracked_s << " s";
  if (m.longest_untracked_s > 0) s << " (from " << m.first_untracked_s << " s)";
  s << "; heading engaged " << 100 * m.heading_engaged_fraction << " % of the frames\n";
  auto servo = [&s](const char* name, const ServoStats& a) {
    s << name << ": output sign changes on " << 100 * a.move_sign_changes
      << " % of the frames (command changes " << 100 * a.cmd_sign_changes << " %), travel "
      << a.travel_cnt_per_s << " counts/s, output RMS " << std::setprecision(2) << a.move_rms_cnt
      << std::setprecision(1) << " counts/frame\n";
  };
  servo("pan", m.pan);
  servo("tilt", m.tilt);
  return s.str();
}

std::string csv(const RunResult& r) {
  std::ostringstream s;
  s.precision(6);
  s << "t_s,state,selected,true_u_px,true_v_px,err_u_px,err_v_px,trk_err_u_px,trk_err_v_px,"
       "features,match_score,derr_u_px,derr_v_px,pan_move_cnt,tilt_move_cnt,pan_cmd,tilt_cmd,"
       "pan_rad,tilt_rad,heading_engaged,heading_by_pan_limit,heading_change_rad,yaw_rad\n";
  for (const FrameRecord& f : r.frames) {
    const bool trk = f.state == tracking::TrackState::tracking;
    const double nan = std::nan("");
    s << f.t_s << ',' << tracking::to_string(f.state) << ',' << f.selected << ','
      << (f.truth_valid ? f.true_u_px : nan) << ',' << (f.truth_valid ? f.true_v_px : nan) << ','
      << (f.truth_valid ? f.err_u_px : nan) << ',' << (f.truth_valid ? f.err_v_px : nan) << ','
      << (trk ? f.trk_err_u_px : nan) << ',' << (trk ? f.trk_err_v_px : nan) << ',' << f.features
      << ',' << f.match_score << ',' << f.tick.derr_u_px << ',' << f.tick.derr_v_px << ','
      << f.tick.pan_move_cnt << ',' << f.tick.tilt_move_cnt << ',' << f.tick.pan_cmd << ','
      << f.tick.tilt_cmd << ',' << f.pan_rad << ',' << f.tilt_rad << ',' << f.tick.heading_engaged
      << ',' << f.tick.heading_by_pan_limit << ',' << f.tick.heading_change_rad << ',' << f.yaw_rad
      << '\n';
  }
  return s.str();
}

}  // namespace vireo::closed_loop
