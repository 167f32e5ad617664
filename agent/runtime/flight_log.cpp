#include "runtime/flight_log.h"

#include <cstdio>
#include <system_error>

#include "io/dataset.h"
#include "protocol/codec.h"
#include "protocol/thumbnail.h"
#include "recorder/log_paths.h"

namespace vireo::runtime {

namespace fs = std::filesystem;
using protocol::TrackingState;
using recorder::LogEvent;

namespace {

// 2000-01-01 in Unix ns: a source whose first stamp is later counts Unix time already.
constexpr std::int64_t kUnixTimeFrom = 946'684'800'000'000'000;

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// "sim-manual", "dataset-flight3", "v4l2-video0": what a file name can carry.
std::string source_tag(const AgentOptions& o) {
  std::string tag = o.source == "sim" ? "sim-" + o.scenario : o.source;
  if (const auto colon = tag.find(':'); colon != std::string::npos) {
    std::string target = tag.substr(colon + 1);
    while (target.size() > 1 && target.back() == '/') target.pop_back();
    tag = tag.substr(0, colon) + "-" + fs::path(target).filename().string();
  }
  return tag;
}

std::string topic_of(const protocol::Message& m) {
  return std::string("/") + protocol::to_string(protocol::type_of(m));
}

std::int64_t stamp_of(const protocol::Message& m) {
  return std::visit(
      [](const auto& v) -> std::int64_t {
        if constexpr (requires { v.stamp_ns; }) {
          return v.stamp_ns;
        } else {
          return -1;
        }
      },
      m);
}

}  // namespace

std::optional<fs::path> flight_log_path(const AgentOptions& options,
                                        std::chrono::system_clock::time_point now) {
  if (options.no_log) return std::nullopt;
  if (options.log_file) return *options.log_file;
  const fs::path dir = options.log_dir.empty() ? recorder::default_log_dir() : options.log_dir;
  return recorder::dated_log_file(dir, "agent", source_tag(options), now);
}

base::Result<std::unique_ptr<FlightLog>, std::string> FlightLog::open(const fs::path& file,
                                                                      const Identity& identity) {
  std::error_code ec;
  if (file.has_parent_path()) {
    fs::create_directories(file.parent_path(), ec);
    if (ec) return file.parent_path().string() + ": cannot create the log folder: " + ec.message();
  }
  flightlog::StringMap meta{{"program", "vireo-agent"},
                            {"agent_version", identity.agent_version},
                            {"command_line", identity.command_line},
                            {"source", identity.source},
                            {"key_id", identity.key_id},
                            {"log_thumbnails", identity.log_thumbnails}};
  if (identity.source == "sim") {
    meta["scenario"] = identity.scenario;
    meta["seed"] = identity.seed ? std::to_string(*identity.seed) : "the scenario's";
  }
  auto r = recorder::Recorder::open(file, {}, meta);
  if (!r) return r.error();
  std::unique_ptr<FlightLog> log(new FlightLog(std::move(*r)));
  LogEvent e;
  e.kind = "start";
  e.text = "vireo-agent " + identity.agent_version + " logging to " + file.string();
  log->event(std::move(e));
  return log;
}

FlightLog::FlightLog(std::unique_ptr<recorder::Recorder> r) : recorder_(std::move(r)) {}

FlightLog::~FlightLog() {
  close("the agent stopped");
}

std::int64_t FlightLog::log_time(std::int64_t stamp_ns) const {
  if (!clock_set_.load(std::memory_order_acquire)) return wall_ns();
  return offset_ns_.load(std::memory_order_relaxed) + stamp_ns;
}

std::int64_t FlightLog::now() const {
  if (!clock_set_.load(std::memory_order_acquire)) return wall_ns();
  return offset_ns_.load(std::memory_order_relaxed) +
         newest_stamp_ns_.load(std::memory_order_relaxed);
}

void FlightLog::source_opened(const sensor::FrameSource& source) {
  flightlog::StringMap meta{{"description", source.description()}};
  std::string cameras;
  for (const sensor::CameraInfo& c : source.cameras()) {
    meta["sensor." + c.name + ".yaml"] = io::sensor_yaml(c);
    char rate[32];
    std::snprintf(rate, sizeof rate, "%g", c.rate_hz);
    cameras += (cameras.empty() ? "" : ", ") + c.name + " " + std::to_string(c.width) + "x" +
               std::to_string(c.height) + " at " + rate + " Hz";
  }
  recorder_->add_metadata("vireo.source", std::move(meta));
  LogEvent e;
  e.kind = "source_opened";
  e.text = source.description() + (cameras.empty() ? "" : ": " + cameras);
  event(std::move(e));
}

void FlightLog::source_event(const sensor::Event& e,
                             const std::optional<protocol::VehicleState>& state) {
  const std::int64_t stamp = sensor::stamp_ns(e);
  if (!clock_set_.load(std::memory_order_acquire)) {
    const std::int64_t offset = stamp >= kUnixTimeFrom ? 0 : wall_ns() - stamp;
    offset_ns_.store(offset, std::memory_order_relaxed);
    newest_stamp_ns_.store(stamp, std::memory_order_relaxed);
    clock_set_.store(true, std::memory_order_release);
    recorder_->add_metadata(
        "vireo.clock",
        {{"log_time_offset_ns", std::to_string(offset)},
         {"rule", offset == 0 ? "the source's stamps are Unix times: log time = source time"
                              : "log time = source time + log_time_offset_ns (the wall time "
                                "of the first source event minus its stamp)"}});
  }
  if (stamp > newest_stamp_ns_.load(std::memory_order_relaxed)) {
    newest_stamp_ns_.store(stamp, std::memory_order_relaxed);
  }
  const bool onboard = std::holds_alternative<sensor::OnboardSample>(e);
  if (onboard) have_onboard_.store(true, std::memory_order_relaxed);
  const bool truth_only = std::holds_alternative<sensor::TruthSample>(e) &&
                          !have_onboard_.load(std::memory_order_relaxed);
  if ((onboard || truth_only) && state)
    recorder_->record("/vehicle_state", log_time(stamp), *state);
}

void FlightLog::message(const protocol::Message& m) {
  // The vehicle state is logged at the source's full rate (source_event), not as streamed.
  if (std::holds_alternative<protocol::VehicleState>(m)) return;
  const std::int64_t stamp = stamp_of(m);
  const std::int64_t t = stamp >= 0 ? log_time(stamp) : now();
  recorder_->record(topic_of(m), t, m);
  const auto* ts = std::get_if<TrackingState>(&m);
  if (!ts) return;
  std::uint8_t before;
  {
    std::lock_guard lock(mutex_);
    before = last_tracking_state_;
    last_tracking_state_ = ts->state;
  }
  // 1 tracking, 2 coasting, 3 lost; 0 idle (no template).
  const bool lost = ts->state == 3 && (before == 1 || before == 2);
  const bool back = ts->state == 1 && before == 3;
  if (!lost && !back) return;
  LogEvent e;
  e.kind = lost ? "target_lost" : "target_reacquired";
  e.frame_stamp_ns = ts->stamp_ns;
  e.reason = ts->reason;
  e.text = (lost ? "target lost" : "target re-acquired") +
           (ts->reason.empty() ? std::string() : ": " + ts->reason);
  recorder_->record_event(t, std::move(e));
}

void FlightLog::thumbnail(const std::vector<std::uint8_t>& transfer) {
  auto th = protocol::decode_thumbnail(transfer);
  if (!th) return;  // the agent made it: cannot happen, and a log never holds a half image
  const std::int64_t t = log_time(th->info.stamp_ns);
  recorder_->record_image("/thumbnail", t, {th->info.camera, "jpeg", std::move(th->jpeg)});
}

void FlightLog::scripted_select(const ScriptedSelect& s, std::int64_t frame_stamp_ns,
                                const std::string& outcome) {
  LogEvent e;
  e.kind = "template_selected";
  e.camera = s.camera;
  e.frame_stamp_ns = frame_stamp_ns;
  e.x_px = s.x_px;
  e.y_px = s.y_px;
  e.width_px = s.width_px;
  e.height_px = s.height_px;
  e.result = outcome.empty() ? "applied" : "rejected";
  e.reason = outcome;
  e.text = "scripted by --select" + (outcome.empty() ? std::string() : ": " + outcome);
  event(std::move(e));
}

void FlightLog::command(const protocol::Command& c, const std::string& outcome) {
  LogEvent e;
  e.kind = "command";
  e.command_id = c.command_id;
  e.command = protocol::to_string(c.kind);
  e.result = outcome.empty() ? "applied" : "rejected";
  e.reason = outcome;
  e.text = std::string("command ") + std::to_string(c.command_id) + " (" + e.command + ") " +
           e.result + (outcome.empty() ? "" : ": " + outcome);
  if (outcome.empty() && c.kind == protocol::CommandKind::select_template) {
    if (auto s = protocol::decode_struct<protocol::SelectTemplate>(c.body)) {
      e.kind = "template_selected";
      e.camera = s->camera;
      e.frame_stamp_ns = s->stamp_ns;
      e.x_px = s->x_px;
      e.y_px = s->y_px;
      e.width_px = s->width_px;
      e.height_px = s->height_px;
    }
  } else if (outcome.empty() && c.kind == protocol::CommandKind::release_template) {
    e.kind = "template_released";
  }
  event(std::move(e));
}

void FlightLog::controller(const std::string& slot, std::uint64_t version,
                           const std::string& sha256_hex, const std::optional<std::string>& file,
                           const std::string& how) {
  LogEvent e;
  e.kind = "controller_installed";
  e.slot = slot;
  e.version = version;
  e.sha256 = sha256_hex;
  e.text = "controller " + slot + ": version " + std::to_string(version) + " " + how;
  const std::string name = "controllers/" + slot + ".v" + std::to_string(version) + ".json";
  bool attach = false;
  {
    std::lock_guard lock(mutex_);
    attach = file && !attached_.count(name);
    if (attach) attached_[name] = true;
    if (attached_.count(name)) e.attachment = name;
  }
  const std::int64_t t = now();
  if (attach) recorder_->attach(name, "application/json", t, {file->begin(), file->end()});
  recorder_->record_event(t, std::move(e));
}

void FlightLog::peer(const std::string& who, bool alive) {
  LogEvent e;
  e.kind = alive ? "link_regained" : "link_lost";
  e.text = (alive ? "hearing " : "lost ") + who;
  event(std::move(e));
}

void FlightLog::event(LogEvent e) {
  recorder_->record_event(now(), std::move(e));
}

void FlightLog::close(const std::string& why) {
  {
    std::lock_guard lock(mutex_);
    if (closed_) return;
    closed_ = true;
  }
  LogEvent e;
  e.kind = "stop";
  e.text = why;
  event(std::move(e));
  recorder_->close();
}

protocol::RecordingStatus FlightLog::status() {
  const recorder::RecorderStats s = recorder_->stats();
  protocol::RecordingStatus out;
  out.state = s.error.empty() ? 1 : 2;
  out.file = recorder_->file().string();
  out.messages = s.written;
  out.dropped = s.dropped_full + s.dropped_failed + s.dropped_bad_time;
  out.bytes = s.bytes;
  out.error = s.error;
  std::uint64_t newly = 0;
  {
    std::lock_guard lock(mutex_);
    if (s.dropped_full > dropped_reported_) newly = s.dropped_full - dropped_reported_;
    dropped_reported_ = s.dropped_full;
  }
  if (newly > 0 && s.error.empty()) {
    LogEvent e;
    e.kind = "log_dropped";
    e.text = std::to_string(newly) + " messages dropped: the logger's queue was full";
    event(std::move(e));
  }
  return out;
}

}  // namespace vireo::runtime
