#include "runtime/telemetry.h"

#include <chrono>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "io/jpeg.h"
#include "link/link.h"
#include "protocol/thumbnail.h"

namespace vireo::runtime {

using protocol::CameraDesc;
using protocol::SetThumbnails;

protocol::StateEstimate to_estimate(const sensor::StateSample& s) {
  const geometry::EulerZyx e = geometry::euler_from_rotation(s.world_q_body.toRotationMatrix());
  protocol::StateEstimate out;
  out.valid = 1;
  out.roll_rad = static_cast<float>(e.roll_rad);
  out.pitch_rad = static_cast<float>(e.pitch_rad);
  out.yaw_rad = static_cast<float>(e.yaw_rad);
  out.north_m = static_cast<float>(s.world_p_m.x());
  out.east_m = static_cast<float>(s.world_p_m.y());
  out.down_m = static_cast<float>(s.world_p_m.z());
  out.vn_mps = static_cast<float>(s.world_v_mps.x());
  out.ve_mps = static_cast<float>(s.world_v_mps.y());
  out.vd_mps = static_cast<float>(s.world_v_mps.z());
  return out;
}

protocol::ThumbnailInfo make_thumbnail(const sensor::Frame& frame, int max_width, int quality,
                                       std::vector<std::uint8_t>& jpeg) {
  const cv::Mat& image = frame.image;
  cv::Mat small = image;
  if (image.cols > max_width) {
    const int h = std::max(
        1, static_cast<int>(std::lround(static_cast<double>(image.rows) * max_width / image.cols)));
    cv::resize(image, small, cv::Size(max_width, h), 0, 0, cv::INTER_AREA);
  }
  // Only a bad image type fails, and frames are 8-bit grey or BGR by the FrameSource contract.
  if (!io::encode_jpeg(small, quality, jpeg).empty()) jpeg.clear();
  protocol::ThumbnailInfo info;
  info.camera = frame.camera;
  info.frame_sequence = frame.sequence;
  info.stamp_ns = frame.stamp_ns;
  info.full_width = static_cast<std::uint16_t>(image.cols);
  info.full_height = static_cast<std::uint16_t>(image.rows);
  info.width = static_cast<std::uint16_t>(small.cols);
  info.height = static_cast<std::uint16_t>(small.rows);
  return info;
}

std::string check_thumbnails(const SetThumbnails& s, const std::vector<CameraDesc>& cameras) {
  bool known = false;
  std::string names;
  for (const CameraDesc& c : cameras) {
    known = known || c.name == s.camera;
    names += (names.empty() ? "" : ", ") + c.name;
  }
  if (!known) {
    return "set_thumbnails: camera '" + s.camera + "' unknown (" +
           (names.empty() ? "the source has no cameras" : names) + ")";
  }
  if (s.max_width < 16 || s.max_width > 4096) {
    return "set_thumbnails: max_width " + std::to_string(s.max_width) + " outside 16..4096";
  }
  if (s.quality < 1 || s.quality > 100) {
    return "set_thumbnails: quality " + std::to_string(s.quality) + " outside 1..100";
  }
  if (!std::isfinite(s.rate_hz) || s.rate_hz < 0 || s.rate_hz > 30) {
    return "set_thumbnails: rate_hz " + std::to_string(s.rate_hz) + " outside 0..30";
  }
  return {};
}

void Telemetry::open(const sensor::FrameSource& source) {
  std::lock_guard lock(mutex_);
  source_ = source.description();
  cameras_.clear();
  for (const sensor::CameraInfo& c : source.cameras()) {
    cameras_.push_back({c.name, static_cast<std::uint16_t>(c.width),
                        static_cast<std::uint16_t>(c.height), static_cast<float>(c.rate_hz)});
  }
  // The default camera is the omni one; a source without it streams its first camera.
  if (check_thumbnails(settings_, cameras_) != "" && !cameras_.empty()) {
    settings_.camera = cameras_.front().name;
  }
}

bool Telemetry::due(float rate_hz, std::int64_t now, std::int64_t& next_ns) {
  if (rate_hz <= 0 || now < next_ns) return false;
  const auto period = static_cast<std::int64_t>(1e9 / rate_hz);
  // Keep the rate when frames come late, without bursts after a stall.
  next_ns = std::max(next_ns + period, now + period / 2);
  return true;
}

void Telemetry::observe(const sensor::Event& event) {
  if (const auto* f = std::get_if<sensor::Frame>(&event)) {
    SetThumbnails s;
    std::optional<SetThumbnails> l;
    bool stream = false, log = false;
    const std::int64_t now = link::steady_now_ns();
    {
      std::lock_guard lock(mutex_);
      s = settings_;
      l = log_settings_;
      if (f->camera != s.camera || f->image.empty()) return;
      stream = due(s.rate_hz, now, next_thumbnail_ns_);
      log = l && due(l->rate_hz, now, next_log_thumbnail_ns_);
    }
    if (stream) {
      protocol::ThumbnailInfo info = make_thumbnail(*f, s.max_width, s.quality, jpeg_);
      info.encode_us = static_cast<std::uint32_t>((link::steady_now_ns() - now) / 1000);
      if (!jpeg_.empty() && on_thumbnail) on_thumbnail(protocol::encode_thumbnail(info, jpeg_));
    }
    if (log) {
      const std::int64_t start = link::steady_now_ns();
      protocol::ThumbnailInfo info = make_thumbnail(*f, l->max_width, l->quality, jpeg_);
      info.encode_us = static_cast<std::uint32_t>((link::steady_now_ns() - start) / 1000);
      if (!jpeg_.empty() && on_log_thumbnail) {
        on_log_thumbnail(protocol::encode_thumbnail(info, jpeg_));
      }
    }
    return;
  }
  std::lock_guard lock(mutex_);
  if (const auto* o = std::get_if<sensor::OnboardSample>(&event)) {
    state_.onboard = to_estimate(*o);
    state_.stamp_ns = std::max(state_.stamp_ns, o->stamp_ns);
    have_state_ = true;
  } else if (const auto* t = std::get_if<sensor::TruthSample>(&event)) {
    state_.truth = to_estimate(*t);
    state_.stamp_ns = std::max(state_.stamp_ns, t->stamp_ns);
    have_state_ = true;
  } else if (const auto* p = std::get_if<sensor::PanTiltSample>(&event)) {
    state_.pantilt_valid = 1;
    state_.pan_rad = static_cast<float>(p->pan_rad);
    state_.tilt_rad = static_cast<float>(p->tilt_rad);
    state_.pan_cmd = static_cast<float>(p->pan_cmd);
    state_.tilt_cmd = static_cast<float>(p->tilt_cmd);
    state_.stamp_ns = std::max(state_.stamp_ns, p->stamp_ns);
    have_state_ = true;
  }
}

std::optional<protocol::VehicleState> Telemetry::vehicle_state() const {
  std::lock_guard lock(mutex_);
  if (!have_state_) return std::nullopt;
  return state_;
}

std::string Telemetry::source() const {
  std::lock_guard lock(mutex_);
  return source_;
}

std::vector<CameraDesc> Telemetry::cameras() const {
  std::lock_guard lock(mutex_);
  return cameras_;
}

SetThumbnails Telemetry::thumbnails() const {
  std::lock_guard lock(mutex_);
  return settings_;
}

std::string Telemetry::set_thumbnails(const SetThumbnails& s) {
  std::lock_guard lock(mutex_);
  if (std::string why = check_thumbnails(s, cameras_); !why.empty()) return why;
  settings_ = s;
  next_thumbnail_ns_ = 0;
  return {};
}

void Telemetry::set_log_thumbnails(const SetThumbnails& s) {
  std::lock_guard lock(mutex_);
  log_settings_ = s;
  next_log_thumbnail_ns_ = 0;
}

}  // namespace vireo::runtime
