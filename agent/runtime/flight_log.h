/// @file
/// The agent's black box (issue 17, docs/log-format.md): everything the agent produces, takes in
/// and decides, into one MCAP file through recorder::Recorder (its own thread, a bounded queue,
/// a chunk on the disk every 0.5 s). The agent's funnels (agent.h) hand it what passes.
///
/// Log time is the source time in ns, moved onto the Unix epoch: a source whose stamps already
/// are Unix times (a dataset recorded so) keeps them; any other (the simulator and cameras count
/// from 0) is offset by the wall time of its first event. The offset is in the "vireo.clock"
/// metadata, so the source time of any message is its log time minus the offset. Before the
/// first source event, and for --source none, log time is the wall clock.
///
/// Thread-safety: every member may be called from any thread; the tracking and peer watches are
/// called from the I/O thread only.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/result.h"
#include "protocol/schema.h"
#include "recorder/recorder.h"
#include "runtime/options.h"
#include "sensor/frame_source.h"

namespace vireo::runtime {

/// The file --log, --log-dir and --no-log name: nullopt with --no-log; --log FILE as given; else
/// `<log dir>/<UTC date and time>_agent_<source>.mcap`, with -2, -3, ... before the extension if
/// that file exists. The log dir is --log-dir, else $VIREO_LOG_DIR, else
/// $XDG_STATE_HOME/vireo/logs, else ~/.local/state/vireo/logs.
std::optional<std::filesystem::path> flight_log_path(const AgentOptions& options,
                                                     std::chrono::system_clock::time_point now);

class FlightLog {
 public:
  /// What the "vireo" metadata record says about this run.
  struct Identity {
    std::string agent_version;
    std::string command_line;
    std::string source;  ///< --source as given
    std::string scenario;
    std::optional<std::uint64_t> seed;
    std::string key_id;          ///< the first 8 bytes of the key's SHA-256, hex; never the key
    std::string log_thumbnails;  ///< --log-thumbnails, described (options.h)
  };

  /// Creates the file (and its folder) and writes the metadata and the "start" event.
  static base::Result<std::unique_ptr<FlightLog>, std::string> open(
      const std::filesystem::path& file, const Identity& identity);
  ~FlightLog();

  // The source thread.
  /// The source's description and cameras (metadata "vireo.source", with each camera's
  /// sensor.yaml) and the "source_opened" event.
  void source_opened(const sensor::FrameSource& source);
  /// Moves the clock; logs the vehicle state at every onboard (else truth) sample.
  void source_event(const sensor::Event& e, const std::optional<protocol::VehicleState>& state);

  // Any thread.
  /// A message the agent sends; its topic is "/" + its type's name. TrackingState also gives
  /// the target_lost and target_reacquired events.
  void message(const protocol::Message& m);
  /// A thumbnail transfer (ThumbnailInfo then the JPEG): the image on "/thumbnail" as
  /// foxglove.CompressedImage, its timestamp the log time of the frame's stamp.
  void thumbnail(const std::vector<std::uint8_t>& transfer);
  /// The --select selection on the frame stamped `frame_stamp_ns` ("" = applied, else the
  /// reason): a template_selected event like an operator's, command_id 0.
  void scripted_select(const ScriptedSelect& s, std::int64_t frame_stamp_ns,
                       const std::string& outcome);
  /// An operator's command and what came of it ("" = applied, else the reason).
  void command(const protocol::Command& c, const std::string& outcome);
  /// A controller file now running in `slot` (at start, installed, or rolled back to): the file
  /// as an attachment "controllers/<slot>.v<version>.json" the first time, and the event.
  void controller(const std::string& slot, std::uint64_t version, const std::string& sha256_hex,
                  const std::optional<std::string>& file, const std::string& how);
  /// A ground station heard again or gone silent.
  void peer(const std::string& who, bool alive);
  void event(recorder::LogEvent e);
  /// The "stop" event, then the summary; the file is complete after it.
  void close(const std::string& why);

  /// For AgentHealth; a drop since the last call is also logged as a "log_dropped" event.
  protocol::RecordingStatus status();
  const std::filesystem::path& file() const { return recorder_->file(); }

  /// Log time of source time `stamp_ns` (see @file).
  std::int64_t log_time(std::int64_t stamp_ns) const;
  /// Log time now: the newest source time seen, or the wall clock before any.
  std::int64_t now() const;

 private:
  explicit FlightLog(std::unique_ptr<recorder::Recorder> r);

  std::unique_ptr<recorder::Recorder> recorder_;
  std::atomic<bool> clock_set_{false};
  std::atomic<std::int64_t> offset_ns_{0};
  std::atomic<std::int64_t> newest_stamp_ns_{0};
  std::atomic<bool> have_onboard_{false};
  std::mutex mutex_;  ///< guards the members below
  std::uint8_t last_tracking_state_ = 0;
  std::map<std::string, bool> attached_;  ///< controller files in the log, by attachment name
  std::uint64_t dropped_reported_ = 0;
  bool closed_ = false;
};

}  // namespace vireo::runtime
