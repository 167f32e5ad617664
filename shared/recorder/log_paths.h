/// @file
/// Where flight logs go, for both programs: the log folder's default and a dated file name that
/// sorts by time and says who wrote it and what it flew.
#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <string_view>

namespace vireo::recorder {

/// $VIREO_LOG_DIR, else $XDG_STATE_HOME/vireo/logs, else ~/.local/state/vireo/logs.
std::filesystem::path default_log_dir();

/// `dir/<UTC time>_<program>_<tag>.mcap` ("2026-12-22T00-01-57Z_agent_sim-manual.mcap"), with
/// -2, -3, ... before the extension while that file exists. `tag` is made file-name safe
/// (letters, digits, '-', '.'; anything else '_').
std::filesystem::path dated_log_file(const std::filesystem::path& dir, std::string_view program,
                                     std::string_view tag,
                                     std::chrono::system_clock::time_point now);

}  // namespace vireo::recorder
