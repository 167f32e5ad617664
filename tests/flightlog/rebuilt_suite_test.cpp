// The suite's unchunked, unpadded variants rebuilt byte for byte from their .json (which lists
// every record of those files): the official writer's data_section_crc and summary_crc then
// hold only if our framing of every record matches the specification exactly, and both readers
// must give back the suite's expected output. This needs only the .json files, so it runs where
// the .mcap files are Git LFS pointers.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "flightlog/codec.h"
#include "flightlog/record_json.h"
#include "flightlog/suite.h"

namespace vireo::flightlog {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace testing;  // NOLINT: the suite helpers

// 6 inputs; the variants without "ch" (chunks) and without "pad" (bytes the .json omits).
constexpr size_t kRebuildableVariants = 54;

std::vector<uint8_t> rebuild(const json& records) {
  std::vector<uint8_t> file(std::begin(kMagic), std::end(kMagic));
  for (const json& r : records) append_record(record_from_json(r), file);
  file.insert(file.end(), std::begin(kMagic), std::end(kMagic));
  return file;
}

bool rebuildable(const fs::path& mcap) {
  const std::string name = mcap.stem().string();
  return name.find("-ch") == std::string::npos && name.find("pad") == std::string::npos;
}

TEST(FlightlogRebuiltSuite, UnchunkedVariantsMatchTheOfficialCrcsAndReadBackAsExpected) {
  const fs::path root = VIREO_MCAP_CONFORMANCE_DIR;
  if (!fs::is_directory(root)) {
    GTEST_SKIP() << "MCAP conformance data not found at " << root
                 << " (set VIREO_MCAP_CONFORMANCE_DIR)";
  }
  size_t rebuilt = 0;
  for (const fs::path& path : suite_files(root)) {
    if (!rebuildable(path)) continue;
    SCOPED_TRACE(path.filename().string());
    ++rebuilt;
    const json expected = expected_records(path);
    const std::vector<uint8_t> file = rebuild(expected);

    const StreamedFile streamed = read_streamed(file);
    ASSERT_FALSE(streamed.error) << streamed.error->message;
    EXPECT_EQ(streamed.complete_bytes, file.size());
    EXPECT_EQ(streamed_json(streamed), expected);
    // Non-zero CRCs are what make this a byte-exact check, not a round trip.
    const auto* footer = std::get_if<Footer>(&streamed.records.back());
    ASSERT_NE(footer, nullptr);
    EXPECT_NE(footer->summary_crc, 0u);
    bool data_crc_checked = false;
    for (const Record& r : streamed.records) {
      if (const auto* end = std::get_if<DataEnd>(&r)) data_crc_checked = end->data_section_crc != 0;
    }
    EXPECT_TRUE(data_crc_checked);

    const Result<IndexedFile> indexed = read_indexed(file);
    ASSERT_TRUE(indexed.ok()) << indexed.error().message;
    EXPECT_EQ(indexed_json(indexed.value()), indexed_expectation(expected));
  }
  EXPECT_EQ(rebuilt, kRebuildableVariants);
}

}  // namespace
}  // namespace vireo::flightlog
