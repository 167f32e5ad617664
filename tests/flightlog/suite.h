/// @file
/// The MCAP conformance suite's expectations (README in the data folder) and our readers'
/// output in the same form.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "flightlog/indexed_reader.h"
#include "flightlog/stream_reader.h"

namespace vireo::flightlog::testing {

std::vector<uint8_t> read_bytes(const std::filesystem::path& path);
/// The "records" list of the .json beside `mcap`.
nlohmann::json expected_records(const std::filesystem::path& mcap);
/// Every .mcap under `root`, sorted.
std::vector<std::filesystem::path> suite_files(const std::filesystem::path& root);
/// A checkout without `git lfs pull` holds 128-byte text pointers in place of the files.
bool is_lfs_pointer(const std::vector<uint8_t>& bytes);

/// The streamed list as the suite writes it (MessageIndex records left out).
nlohmann::json streamed_json(const StreamedFile& file);
/// What an indexed reader must produce from the suite's record list.
nlohmann::json indexed_expectation(const nlohmann::json& records);
nlohmann::json indexed_json(const IndexedFile& file);

}  // namespace vireo::flightlog::testing
