#include "runtime/source_pump.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "io/dataset.h"
#include "io/sources.h"
#include "runtime/guarded.h"

namespace vireo::runtime {

std::string progress_line(std::uint64_t frames, double elapsed_s, double done_s, double total_s) {
  char buf[160];
  const double rate = elapsed_s > 0 ? static_cast<double>(frames) / elapsed_s : 0;
  int n = std::snprintf(buf, sizeof buf, "%llu frames, %.1f frames/s",
                        static_cast<unsigned long long>(frames), rate);
  if (total_s > 0) {
    const double f = std::clamp(done_s / total_s, 0.0, 1.0);
    n += std::snprintf(buf + n, sizeof buf - n, ", %.0f%% (%.1f of %.1f s)", 100 * f, done_s,
                       total_s);
    if (f > 0.001 && elapsed_s > 0.5) {
      const double left = elapsed_s * (1 - f) / f;
      std::snprintf(buf + n, sizeof buf - n, ", %.0f s left", std::ceil(left));
    }
  }
  return buf;
}

SourcePump::SourcePump(Factory factory, PumpConfig config, Log log, Finished finished)
    : factory_(std::move(factory)),
      config_(std::move(config)),
      log_(std::move(log)),
      finished_(std::move(finished)) {}

SourcePump::~SourcePump() {
  stop();
}

void SourcePump::start() {
  thread_ = std::thread([this] { run(); });
}

void SourcePump::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

PumpStats SourcePump::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

void SourcePump::run() {
  int code = 1;
  if (auto what = run_guarded([&] { code = run_source(); })) {
    log_("vireo-agent: source thread: " + *what);
    code = 1;
  }
  actuators_ = nullptr;
  // A failure is reported even while stopping; a clean end only when the pump ended by itself.
  if (finished_ && (code != 0 || !stop_)) finished_(code);
}

int SourcePump::run_source() {
  auto made = factory_();
  if (!made) {
    log_("vireo-agent: " + made.error());
    return 1;
  }
  std::unique_ptr<sensor::FrameSource> source = std::move(*made);
  if (config_.realtime && !source->live()) {
    source = std::make_unique<io::PacedSource>(std::move(source));
  }
  actuators_ = source->actuators();
  log_("source " + source->description() + ": " + std::to_string(source->cameras().size()) +
       " cameras" + (config_.realtime ? ", real time" : ", as fast as possible"));
  if (on_open) {
    if (std::string why = on_open(*source); !why.empty()) {
      log_("vireo-agent: " + why);
      return 2;
    }
  }
  int code = 1;
  // Caught here, not only in run(): the consumers are closed while the source still exists.
  if (auto what = run_guarded([&] { code = pump(*source); })) {
    log_("vireo-agent: source thread: " + *what);
    code = 1;
  }
  if (on_close) on_close();
  actuators_ = nullptr;
  return code;
}

namespace {

// Progress on stderr while the pump runs (PumpConfig::progress): on a terminal one line rewritten
// twice a second, otherwise a line every 5 s.
class ProgressReport {
 public:
  ProgressReport(const PumpConfig& config, std::chrono::steady_clock::time_point wall_start,
                 std::optional<std::pair<std::int64_t, std::int64_t>> span)
      : terminal_(config.progress_terminal),
        wall_start_(wall_start),
        next_(wall_start),
        span_(span) {
    if (span_) total_s_ = static_cast<double>(span_->second - span_->first) * 1e-9;
    if (config.duration_s > 0 && (total_s_ == 0 || config.duration_s < total_s_)) {
      total_s_ = config.duration_s;
    }
  }

  // After the event stamped `stamp_ns`; `s` counts it.
  void update(std::int64_t stamp_ns, const PumpStats& s) {
    const auto now = std::chrono::steady_clock::now();
    if (now < next_) return;
    next_ = now + std::chrono::milliseconds(terminal_ ? 500 : 5000);
    const double elapsed = std::chrono::duration<double>(now - wall_start_).count();
    const double done =
        static_cast<double>(stamp_ns - (span_ ? span_->first : s.first_stamp_ns)) * 1e-9;
    const std::string line = progress_line(s.frames, elapsed, done, total_s_);
    if (terminal_) {
      std::fprintf(stderr, "\r\033[Kprogress: %s", line.c_str());
      printed_ = true;
    } else {
      std::fprintf(stderr, "progress: %s\n", line.c_str());
    }
    std::fflush(stderr);
  }

  // Clears the terminal's progress line.
  void finish() const {
    if (printed_) std::fputs("\r\033[K", stderr);
  }

 private:
  bool terminal_;
  std::chrono::steady_clock::time_point wall_start_;
  std::chrono::steady_clock::time_point next_;
  std::optional<std::pair<std::int64_t, std::int64_t>> span_;
  double total_s_ = 0;
  bool printed_ = false;
};

// "source: 1500 frames, 8600 events, 20.00 s of source time in 17.71 s (84.7 frames/s)".
std::string summary_line(const PumpStats& s, double elapsed_s) {
  const double covered =
      s.first_stamp_ns >= 0 ? static_cast<double>(s.last_stamp_ns - s.first_stamp_ns) * 1e-9 : 0;
  char summary[200];
  std::snprintf(summary, sizeof summary,
                "source: %llu frames, %llu events, %.2f s of source time in %.2f s (%.1f frames/s)",
                static_cast<unsigned long long>(s.frames),
                static_cast<unsigned long long>(s.events), covered, elapsed_s,
                elapsed_s > 0 ? static_cast<double>(s.frames) / elapsed_s : 0.0);
  return summary;
}

}  // namespace

int SourcePump::pump(sensor::FrameSource& source) {
  std::unique_ptr<io::DatasetWriter> writer;
  if (config_.record_dir) {
    auto w = io::DatasetWriter::create(*config_.record_dir, source.cameras());
    if (!w) {
      log_("vireo-agent: --record-dataset: " + w.error());
      return 1;
    }
    writer = std::move(*w);
    log_("recording the dataset into " + config_.record_dir->string());
  }
  const auto wall_start = std::chrono::steady_clock::now();
  ProgressReport progress(config_, wall_start, source.span_ns());
  const std::int64_t duration_ns =
      static_cast<std::int64_t>(std::llround(config_.duration_s * 1e9));
  int code = 0;
  bool duration_reached = false;

  while (!stop_) {
    std::optional<sensor::Event> e = source.next();
    if (!e) {
      duration_reached = config_.source_enforces_duration && config_.duration_s > 0;
      break;
    }
    const std::int64_t t = sensor::stamp_ns(*e);
    PumpStats s;
    {
      std::lock_guard lock(mutex_);
      if (stats_.first_stamp_ns < 0) stats_.first_stamp_ns = t;
      if (duration_ns > 0 && t - stats_.first_stamp_ns >= duration_ns) {
        duration_reached = true;
        break;
      }
      ++stats_.events;
      if (std::holds_alternative<sensor::Frame>(*e)) ++stats_.frames;
      stats_.last_stamp_ns = t;
      s = stats_;
    }
    if (writer) {
      if (auto err = writer->write(*e)) {
        log_("vireo-agent: --record-dataset: " + *err);
        code = 1;
        break;
      }
    }
    if (on_event) on_event(*e);
    if (config_.progress) progress.update(t, s);
  }
  progress.finish();
  if (writer) {
    if (auto err = writer->close()) {
      log_("vireo-agent: --record-dataset: " + *err);
      code = 1;
    }
  }
  if (code == 0 && !source.error().empty()) {
    log_("vireo-agent: source failed: " + source.error());
    code = 1;
  }
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  log_(summary_line(stats(), elapsed));
  if (writer && code == 0) {
    log_("recorded " + std::to_string(writer->frames_written()) + " frames into " +
         config_.record_dir->string());
  }
  if (code == 0 && !stop_) log_(duration_reached ? "duration reached" : "source finished");
  return code;
}

}  // namespace vireo::runtime
