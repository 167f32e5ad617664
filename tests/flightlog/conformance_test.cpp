// The MCAP project's reader conformance suite (README in the data folder): every .mcap read
// streamed and indexed, compared exactly with the .json beside it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "flightlog/indexed_reader.h"
#include "flightlog/stream_reader.h"
#include "flightlog/suite.h"

namespace vireo::flightlog {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace testing;  // NOLINT: the suite helpers

constexpr size_t kSuiteFiles = 416;  // the README's count

TEST(FlightlogConformance, EveryFileReadsStreamedAndIndexedAsTheSuiteExpects) {
  const fs::path root = VIREO_MCAP_CONFORMANCE_DIR;
  if (!fs::is_directory(root)) {
    GTEST_SKIP() << "MCAP conformance data not found at " << root
                 << " (set VIREO_MCAP_CONFORMANCE_DIR)";
  }
  const std::vector<fs::path> files = suite_files(root);
  ASSERT_EQ(files.size(), kSuiteFiles);
  const size_t pointers = std::count_if(
      files.begin(), files.end(), [](const fs::path& p) { return is_lfs_pointer(read_bytes(p)); });
  if (pointers == files.size()) {
    GTEST_SKIP() << "all " << pointers << " .mcap files under " << root
                 << " are Git LFS pointers, not MCAP data (run git lfs pull there)";
  }
  ASSERT_EQ(pointers, 0u) << "some .mcap files are Git LFS pointers: a partial checkout";
  size_t streamed_passes = 0, indexed_passes = 0;
  for (const fs::path& path : files) {
    SCOPED_TRACE(path.filename().string());
    const std::vector<uint8_t> bytes = read_bytes(path);
    const json expected = expected_records(path);

    const StreamedFile streamed = read_streamed(bytes);
    EXPECT_FALSE(streamed.error) << streamed.error->message;
    const json streamed_out = streamed_json(streamed);
    EXPECT_EQ(streamed_out, expected);
    if (!streamed.error && streamed_out == expected) ++streamed_passes;

    const Result<IndexedFile> indexed = read_indexed(bytes);
    ASSERT_TRUE(indexed.ok()) << indexed.error().message;
    const json indexed_out = indexed_json(indexed.value());
    EXPECT_EQ(indexed_out, indexed_expectation(expected));
    if (indexed_out == indexed_expectation(expected)) ++indexed_passes;
  }
  std::cout << "MCAP conformance: streamed " << streamed_passes << "/" << files.size()
            << ", indexed " << indexed_passes << "/" << files.size() << "\n";
  EXPECT_EQ(streamed_passes, kSuiteFiles);
  EXPECT_EQ(indexed_passes, kSuiteFiles);
}

}  // namespace
}  // namespace vireo::flightlog
