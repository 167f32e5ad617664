/// @file
/// The end of an MCAP file, for both summary readers (indexed_reader.h, summary_reader.h): the
/// Footer record before the trailing magic, and the summary's CRC.
#pragma once

#include <cstdint>
#include <optional>
#include <span>

#include "flightlog/records.h"
#include "flightlog/result.h"

namespace vireo::flightlog {

/// The Footer, and where its record starts; an error for a file without both magics or whose
/// last record is not a Footer.
Result<Footer> footer_of(std::span<const uint8_t> file, uint64_t& footer_offset);

/// nullopt when `footer.summary_crc` is 0 or matches the summary and offset sections and the
/// footer up to the CRC; else the error, at the footer.
std::optional<Error> check_summary_crc(std::span<const uint8_t> file, const Footer& footer,
                                       uint64_t footer_offset);

}  // namespace vireo::flightlog
