/// @file
/// Records as the MCAP conformance suite's .json lists them: {"type", "fields": [[name, value]]}
/// with fields sorted by name, integers as decimal strings, bytes as arrays of decimal strings.
#pragma once

#include <nlohmann/json.hpp>

#include "flightlog/records.h"

namespace vireo::flightlog::testing {

nlohmann::json record_json(const Record& record);

}  // namespace vireo::flightlog::testing

namespace vireo::flightlog::testing {

/// The inverse of record_json, for the record types the suite lists (not Chunk, MessageIndex).
/// Attachment CRCs are left 0: append_record computes them.
Record record_from_json(const nlohmann::json& record);

}  // namespace vireo::flightlog::testing
