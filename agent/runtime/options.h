/// @file
/// The agent's command line (design.md §3.1). Options arrive with the features they drive.
/// `--duration` counts source time: simulated seconds, dataset seconds, or wall seconds for a live
/// camera or --source none.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "base/result.h"

namespace vireo::runtime {

/// --select CAMERA:X,Y,W,H@SECONDS: a template selection, scripted. The box is in that camera's
/// full-resolution pixels of the frame SECONDS after the source's first frame.
struct ScriptedSelect {
  std::string camera;
  double x_px = 0, y_px = 0, width_px = 0, height_px = 0;
  double at_s = 0;
};

/// Parses the --select text, or says what is wrong with it.
base::Result<ScriptedSelect, std::string> parse_select(const std::string& text);

/// --log-thumbnails RATE_HZ[:WIDTH_PX[:QUALITY]]: the flight log's own thumbnails of the
/// streamed camera, independent of the link's. The bounds are set_thumbnails' (0..30 Hz, 0 =
/// none; 16..4096 px; 1..100); what is left out is the stream's default.
struct LogThumbnails {
  double rate_hz = 10;
  int max_width = 320;
  int quality = 70;
};

/// Parses the --log-thumbnails text, or says what is wrong with it.
base::Result<LogThumbnails, std::string> parse_log_thumbnails(const std::string& text);
/// "2 Hz, 160 px, quality 70", "none": the log's `vireo` metadata.
std::string describe(const std::optional<LogThumbnails>& t);

struct AgentOptions {
  /// Where frames come from: "none" (link only), "sim", "dataset:DIR", "v4l2:/dev/videoN",
  /// "video:FILE" (see io::parse_source_spec). The default stays "none" so a bare agent is the
  /// light link-only process the link tests measure; `./vireo demo` passes --source sim.
  std::string source = "none";
  std::string scenario = "manual";      ///< --source sim: a name in scenarios_dir or a .yaml path
  std::filesystem::path scenarios_dir;  ///< default: the build's resources/scenarios
  enum class Speed { realtime, max } speed = Speed::realtime;
  std::optional<std::uint64_t> seed;  ///< --source sim: overrides the scenario's seed
  std::optional<std::filesystem::path> record_dataset;
  bool progress = false;  ///< force the progress line (default: on a terminal with --speed max)
  std::filesystem::path
      controllers_dir;        ///< pan.json, tilt.json, heading.json; default: the build's
  double state_rate_hz = 20;  ///< VehicleState messages per second
  std::optional<std::filesystem::path> estimates_dir;  ///< --estimates: one CSV per loop
  std::optional<ScriptedSelect> select;                ///< --select
  bool heading_control = false;  ///< --heading-control: the heading controller may turn the vehicle
  /// The flight log (runtime/flight_log.h): --log FILE, else a dated file in --log-dir; none
  /// with --no-log.
  std::optional<std::filesystem::path> log_file;
  std::filesystem::path log_dir;
  bool no_log = false;
  /// --log-thumbnails; nullopt = the log records the streamed thumbnails.
  std::optional<LogThumbnails> log_thumbnails;

  std::string listen = "0.0.0.0:47800";
  std::vector<std::string> gs;  ///< ground stations to push to without waiting to hear them
  std::filesystem::path key_file;
  bool no_link = false;
  double duration_s = 0;  ///< 0 = until SIGINT/SIGTERM
  int vehicle_id = 1;
  double health_rate_hz = 10;
  std::optional<std::filesystem::path> gen_key;  ///< write a key and exit

  std::string version;       ///< the agent's, for the flight log's metadata
  std::string command_line;  ///< as given, likewise
};

/// What parsing decided: run with options, or exit now with a code and text (help, version,
/// or a one-line error).
struct ParseOutcome {
  std::optional<AgentOptions> options;
  int exit_code = 0;
  std::string text;
};

ParseOutcome parse_agent_options(int argc, const char* const* argv, const std::string& version);

}  // namespace vireo::runtime
