/// @file
/// One record's content to its struct and back. Fields past the known ones are skipped ("pad"),
/// as the specification asks of readers, so newer writers stay readable.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "flightlog/records.h"
#include "flightlog/result.h"

namespace vireo::flightlog {

/// The record of `opcode` in `content`; nullopt for opcodes this reader does not know.
/// Errors name the record and the field ("Chunk record: compression: needs 4 bytes, 2 remain").
Result<std::optional<Record>> parse_record(uint8_t opcode, std::span<const uint8_t> content);

/// The record's opcode.
Opcode opcode_of(const Record& record);

/// <opcode><u64 content length><content>, appended to `out`.
void append_record(const Record& record, std::vector<uint8_t>& out);

}  // namespace vireo::flightlog
