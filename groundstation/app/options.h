/// @file
/// The ground station's command line: vireo-groundstation [--agent HOST:PORT] [--key FILE]
/// [--panel NAME] [--camera NAME] [--no-record | --record-dir DIR]
/// [--screenshot FILE.png [--screenshot-after SECONDS]].
#pragma once

#include <optional>
#include <string>

namespace vireo::gsapp {

struct GroundStationOptions {
  std::string agent;     ///< "" = not given
  std::string key_file;  ///< "" = not given
  /// The right-hand panel shown at start: charts, attitude, stereo or tracking ("" = as saved).
  std::string panel;
  /// The camera to watch: asked for (set_thumbnails) once the agent lists it ("" = as streamed).
  std::string camera;
  /// Save the window to this PNG after `screenshot_after_s` seconds, then quit ("" = no).
  std::string screenshot_file;
  double screenshot_after_s = 5;
  bool no_record = false;  ///< --no-record
  std::string record_dir;  ///< --record-dir; "" = as remembered
};

/// What parsing decided: run with options, or exit now with a code and text (help, version, or a
/// one-line error).
struct OptionsOutcome {
  std::optional<GroundStationOptions> options;
  int exit_code = 0;
  std::string text;
};

/// Parses and validates: a given --agent must parse as HOST:PORT and a given --key must load, so
/// a bad value exits with one clear line before any window opens. Needs no display.
OptionsOutcome parse_groundstation_options(int argc, const char* const* argv,
                                           const std::string& version);

}  // namespace vireo::gsapp
