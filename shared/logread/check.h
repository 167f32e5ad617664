/// @file
/// `vireo-log check`: everything that can be wrong with a log, every problem listed (not only the
/// first): each chunk's CRC (every chunk the index names is read on its own, so one bad chunk
/// does not hide the next), the data section, summary and attachment CRCs, a file cut short,
/// the two readers (streamed, indexed) and the Statistics record agreeing on the message count,
/// and every message being JSON that matches its channel's schema (schema_check.h).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace vireo::logread {

struct CheckReport {
  std::vector<std::string> problems;  ///< each names the file and what is wrong
  std::uint64_t messages = 0;         ///< checked against their schemas
  std::uint64_t chunks = 0;
  std::uint64_t channels = 0;
};

/// `name` (the path) starts every problem.
CheckReport check_log(const std::string& name, std::span<const std::uint8_t> bytes);

}  // namespace vireo::logread
