/// @file
/// The agent's command line (design.md §3.1). Options arrive with the features they drive.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "protocol/result.h"

namespace vireo::runtime {

struct AgentOptions {
  std::string listen = "0.0.0.0:47800";
  std::vector<std::string> gs;  ///< ground stations to push to without waiting to hear them
  std::filesystem::path key_file;
  bool no_link = false;
  double duration_s = 0;  ///< 0 = until SIGINT/SIGTERM
  int vehicle_id = 1;
  double health_rate_hz = 10;
  std::optional<std::filesystem::path> gen_key;  ///< write a key and exit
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
