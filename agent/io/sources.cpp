#include "io/sources.h"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "io/video_plugin.h"

namespace vireo::io {

using base::Result;
using sensor::CameraInfo;
using sensor::Event;
using sensor::Frame;
using sensor::FrameSource;

// --- dataset
// ---------------------------------------------------------------------------------------

Result<std::unique_ptr<DatasetSource>, std::string> DatasetSource::open(const fs::path& dir) {
  auto r = DatasetReader::open(dir);
  if (!r) return r.error();
  return std::make_unique<DatasetSource>(std::move(*r));
}

// --- video
// -----------------------------------------------------------------------------------------

namespace {

// Finds and loads libvireo_io_video.so: $VIREO_VIDEO_PLUGIN, the build's own copy, or next to the
// executable. Loaded once for the process and never unloaded.
base::Result<const VireoVideoApi*, std::string> video_api() {
  static std::mutex mutex;
  static const VireoVideoApi* api = nullptr;
  std::lock_guard lock(mutex);
  if (api) return api;
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("VIREO_VIDEO_PLUGIN")) candidates.push_back(env);
#ifdef VIREO_VIDEO_PLUGIN_PATH
  candidates.push_back(VIREO_VIDEO_PLUGIN_PATH);
#endif
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back((exe.parent_path() / "libvireo_io_video.so").string());
  std::string tried;
  for (const std::string& c : candidates) {
    void* h = ::dlopen(c.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) {
      tried += (tried.empty() ? "" : "; ") + std::string(::dlerror());
      continue;
    }
    using Fn = const VireoVideoApi* (*)();
    auto fn = reinterpret_cast<Fn>(::dlsym(h, "vireo_video_api"));
    if (fn && fn() && fn()->version == kVireoVideoApiVersion) {
      api = fn();
      return api;
    }
    tried += (tried.empty() ? "" : "; ") + c + ": not a Vireo video plugin of this version";
  }
  return "video support (libvireo_io_video.so) not found: " + tried;
}

}  // namespace

struct VideoSource::Capture {
  const VireoVideoApi* api = nullptr;
  void* handle = nullptr;
  ~Capture() {
    if (handle) api->close(handle);
  }
};

VideoSource::~VideoSource() = default;

Result<std::unique_ptr<VideoSource>, std::string> VideoSource::open(
    const std::string& target, bool device, const std::string& camera_name,
    const std::optional<fs::path>& calibration) {
  std::unique_ptr<VideoSource> s(new VideoSource());
  s->cap_ = std::make_unique<Capture>();
  s->target_ = target;
  s->device_ = device;
  const std::string name = (device ? "v4l2:" : "video:") + target;
  std::error_code ec;
  if (!device && !fs::is_regular_file(target, ec)) return name + ": no such file";
  auto api = video_api();
  if (!api) return name + ": " + api.error();
  s->cap_->api = *api;
  int w = 0, h = 0;
  double fps = 0;
  s->cap_->handle = s->cap_->api->open(target.c_str(), device ? 1 : 0, &w, &h, &fps);
  if (!s->cap_->handle) return name + ": cannot open";
  if (!(fps > 0 && fps < 1000)) fps = 30;
  CameraInfo c;
  if (calibration) {
    std::ifstream in(*calibration, std::ios::binary);
    if (!in) return calibration->string() + ": cannot read";
    std::ostringstream text;
    text << in.rdbuf();
    auto parsed = parse_sensor_yaml(text.str(), calibration->string());
    if (!parsed) return parsed.error();
    c = parsed->camera;
    if (c.width != w || c.height != h) {
      return calibration->string() + ": resolution " + std::to_string(c.width) + "x" +
             std::to_string(c.height) + " does not match the video's " + std::to_string(w) + "x" +
             std::to_string(h);
    }
  } else {
    const camera::PinholeCamera p = camera::pinhole_from_fov(w, h, geometry::rad(60));
    c.width = w;
    c.height = h;
    c.rate_hz = fps;
    c.intrinsics = {p.fu, p.fv, p.cu, p.cv};
    c.comment = "uncalibrated: 60 deg horizontal field of view assumed";
  }
  c.name = camera_name;
  s->cameras_.push_back(c);
  s->start_ = std::chrono::steady_clock::now();
  return s;
}

std::optional<Event> VideoSource::next() {
  if (!error_.empty()) return std::nullopt;
  Frame f;
  double ms = -1;
  if (!cap_->api->read(cap_->handle, &f.image, &ms) || f.image.empty()) {
    if (device_) error_ = "v4l2:" + target_ + ": the device stopped delivering frames";
    return std::nullopt;
  }
  f.camera = cameras_[0].name;
  f.camera_index = 0;
  f.sequence = sequence_++;
  if (device_) {
    f.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                     std::chrono::steady_clock::now() - start_)
                     .count();
  } else if (ms >= 0) {
    f.stamp_ns = std::llround(ms * 1e6);
  } else {
    f.stamp_ns = std::llround(static_cast<double>(f.sequence) * 1e9 / cameras_[0].rate_hz);
  }
  if (f.stamp_ns <= last_stamp_) f.stamp_ns = last_stamp_ + 1;  // keep the stream increasing
  last_stamp_ = f.stamp_ns;
  return f;
}

std::string VideoSource::description() const {
  return (device_ ? "v4l2:" : "video:") + target_;
}

// --- pacing
// ----------------------------------------------------------------------------------------

PacedSource::PacedSource(std::unique_ptr<FrameSource> inner, double speed)
    : inner_(std::move(inner)), speed_(speed > 0 ? speed : 1.0) {}

std::optional<Event> PacedSource::next() {
  std::optional<Event> e = inner_->next();
  if (!e || inner_->live()) return e;
  const std::int64_t t = stamp_ns(*e);
  if (!first_stamp_) {
    first_stamp_ = t;
    start_ = std::chrono::steady_clock::now();
    return e;
  }
  const auto due = start_ + std::chrono::nanoseconds(static_cast<std::int64_t>(
                                static_cast<double>(t - *first_stamp_) / speed_));
  std::this_thread::sleep_until(due);
  return e;
}

// --- scenarios and specs
// ---------------------------------------------------------------------------

Result<SourceSpec, std::string> parse_source_spec(const std::string& text) {
  const auto with = [&](const std::string& prefix) -> std::optional<std::string> {
    if (text.rfind(prefix, 0) != 0) return std::nullopt;
    return text.substr(prefix.size());
  };
  if (text == "sim") return SourceSpec{SourceSpec::Kind::sim, ""};
  if (auto t = with("dataset:")) {
    if (t->empty()) return std::string("dataset: needs a directory: dataset:DIR");
    return SourceSpec{SourceSpec::Kind::dataset, *t};
  }
  if (auto t = with("v4l2:")) {
    if (t->empty()) return std::string("v4l2: needs a device: v4l2:/dev/videoN");
    return SourceSpec{SourceSpec::Kind::v4l2, *t};
  }
  if (auto t = with("video:")) {
    if (t->empty()) return std::string("video: needs a file: video:FILE");
    return SourceSpec{SourceSpec::Kind::video, *t};
  }
  return "unknown source '" + text + "': expected sim, dataset:DIR, v4l2:/dev/videoN or video:FILE";
}

}  // namespace vireo::io
