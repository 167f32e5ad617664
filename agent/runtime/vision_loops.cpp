#include "runtime/vision_loops.h"

#include <utility>
#include <variant>

#include "link/link.h"

namespace vireo::runtime {

using link::steady_now_ns;

VisionLoops::VisionLoops(const AgentOptions& options, Publish publish, Log log)
    : lockstep_(options.speed == AgentOptions::Speed::max),
      estimates_dir_(options.estimates_dir),
      select_(options.select),
      heading_control_(options.heading_control),
      publish_(std::move(publish)),
      log_(std::move(log)) {}

std::string VisionLoops::open(sensor::FrameSource& source,
                              const control::ControllerSet& controllers) {
  const auto& cameras = source.cameras();
  std::string names;
  for (const auto& c : cameras) names += (names.empty() ? "" : ", ") + c.name;
  if (select_ && sensor::camera_index(cameras, select_->camera) < 0) {
    return "--select: camera '" + select_->camera + "' is not in the source (" + names + ")";
  }
  VisionLoopConfig vc;
  vc.lockstep = lockstep_;
  vc.estimates_dir = estimates_dir_;
  if (const int omni = sensor::camera_index(cameras, "cam_omni"); omni >= 0) {
    auto loop = AttitudeLoop::create(cameras[static_cast<std::size_t>(omni)], vc,
                                     [this](const protocol::AttitudeEstimate& m) { publish_(m); });
    if (!loop) return loop.error();
    attitude_ = std::move(*loop);
  }
  const int left = sensor::camera_index(cameras, "cam_left");
  const int right = sensor::camera_index(cameras, "cam_right");
  if (left >= 0 && right >= 0) {
    auto loop = StereoLoop::create(cameras[static_cast<std::size_t>(left)],
                                   cameras[static_cast<std::size_t>(right)], vc,
                                   [this](const protocol::StereoEstimate& m) { publish_(m); });
    if (!loop) return loop.error();
    stereo_ = std::move(*loop);
  } else if (left >= 0 || right >= 0) {
    log_(std::string("stereo: only ") + (left >= 0 ? "cam_left" : "cam_right") +
         " in the source; the stereo loop is off");
  }
  const std::string track_camera = select_ ? select_->camera : "cam_track";
  const int k = sensor::camera_index(cameras, track_camera);
  if (k >= 0) {
    TrackingLoopConfig tc;
    tc.lockstep = lockstep_;
    tc.estimates_dir = estimates_dir_;
    tc.select = select_;
    tc.heading_control = heading_control_;
    tc.on_scripted = on_scripted_select;
    tc.observe = on_tracking_tick;
    auto loop = TrackingLoop::create(
        cameras[static_cast<std::size_t>(k)], controllers, source.actuators(), tc,
        [this](const protocol::TrackingState& m) { publish_(m); },
        [this](const std::string& line) { log_(line); });
    if (!loop) return loop.error();
    std::lock_guard lock(mutex_);
    tracking_ = std::move(*loop);
  }
  return {};
}

bool VisionLoops::close() {
  std::shared_ptr<TrackingLoop> t;
  {
    std::lock_guard lock(mutex_);
    t = std::move(tracking_);
  }
  std::vector<std::string> errors;
  if (attitude_) errors.insert(errors.end(), {attitude_->error(), attitude_->failure()});
  if (stereo_) errors.insert(errors.end(), {stereo_->error(), stereo_->failure()});
  if (t) errors.insert(errors.end(), {t->error(), t->failure()});
  bool ok = true;
  for (const std::string& e : errors) {
    if (e.empty()) continue;
    log_("vireo-agent: " + e);
    ok = false;
  }
  attitude_.reset();
  stereo_.reset();
  // The tracking loop is destroyed here too; an operator command holding a reference finishes
  // first.
  return ok;
}

void VisionLoops::dispatch(const sensor::Event& e) {
  if (const auto* f = std::get_if<sensor::Frame>(&e)) {
    if (attitude_ && f->camera == attitude_->camera()) attitude_->on_frame(*f);
    if (stereo_) stereo_->on_frame(*f);
  }
  {
    // The loops' rates for AgentHealth, read on the I/O thread.
    const std::int64_t now = steady_now_ns();
    if (now - vision_stats_ns_ > 200'000'000) {
      std::vector<protocol::LoopStat> stats;
      if (attitude_) stats.push_back(attitude_->stat(now));
      if (stereo_) stats.push_back(stereo_->stat(now));
      std::lock_guard lock(mutex_);
      vision_stats_ = std::move(stats);
      vision_stats_ns_ = now;
    }
  }
  auto t = tracking();
  if (!t) return;
  if (const auto* f = std::get_if<sensor::Frame>(&e)) {
    if (f->camera == t->camera()) t->on_frame(*f);
  } else if (const auto* o = std::get_if<sensor::OnboardSample>(&e)) {
    t->on_onboard(*o);
  } else if (const auto* p = std::get_if<sensor::PanTiltSample>(&e)) {
    t->on_pantilt(*p);
  }
}

std::shared_ptr<TrackingLoop> VisionLoops::tracking() const {
  std::lock_guard lock(mutex_);
  return tracking_;
}

std::vector<protocol::LoopStat> VisionLoops::stats(std::int64_t now_ns) const {
  std::vector<protocol::LoopStat> stats;
  {
    std::lock_guard lock(mutex_);
    stats = vision_stats_;
  }
  if (auto t = tracking()) stats.push_back(t->stat(now_ns));
  return stats;
}

}  // namespace vireo::runtime
