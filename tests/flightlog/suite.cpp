#include "flightlog/suite.h"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <map>

#include "flightlog/record_json.h"

namespace vireo::flightlog::testing {

using nlohmann::json;
namespace fs = std::filesystem;
namespace {

std::string field(const json& record, const std::string& name) {
  for (const json& f : record["fields"]) {
    if (f[0] == name) return f[1].get<std::string>();
  }
  return "";
}

}  // namespace

std::vector<uint8_t> read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

json expected_records(const fs::path& mcap) {
  std::ifstream in(fs::path(mcap).replace_extension(".json"));
  return json::parse(in)["records"];
}

// The README: Chunk and MessageIndex records are not listed (chunks appear expanded).
json streamed_json(const StreamedFile& file) {
  json out = json::array();
  for (const Record& r : file.records) {
    if (!std::holds_alternative<MessageIndex>(r)) out.push_back(record_json(r));
  }
  return out;
}

// Schemas then channels (each id once, by id), messages by log_time (ties in file order),
// then the statistics records.
json indexed_expectation(const json& records) {
  std::map<uint64_t, json> schemas, channels;
  std::vector<json> messages;
  json statistics = json::array();
  for (const json& r : records) {
    const std::string type = r["type"];
    if (type == "Schema") schemas.emplace(std::stoull(field(r, "id")), r);
    if (type == "Channel") channels.emplace(std::stoull(field(r, "id")), r);
    if (type == "Message") messages.push_back(r);
    if (type == "Statistics") statistics.push_back(r);
  }
  std::stable_sort(messages.begin(), messages.end(), [](const json& a, const json& b) {
    return std::stoull(field(a, "log_time")) < std::stoull(field(b, "log_time"));
  });
  json out = json::array();
  for (auto& [id, s] : schemas) out.push_back(s);
  for (auto& [id, c] : channels) out.push_back(c);
  for (auto& m : messages) out.push_back(m);
  for (auto& s : statistics) out.push_back(s);
  return out;
}

json indexed_json(const IndexedFile& file) {
  json out = json::array();
  for (const Schema& s : file.schemas) out.push_back(record_json(s));
  for (const Channel& c : file.channels) out.push_back(record_json(c));
  for (const Message& m : file.messages) out.push_back(record_json(m));
  if (file.statistics) out.push_back(record_json(*file.statistics));
  return out;
}

// A checkout without `git lfs pull` holds 128-byte text pointers in place of the files.
bool is_lfs_pointer(const std::vector<uint8_t>& bytes) {
  const std::string prefix = "version https://git-lfs";
  return bytes.size() >= prefix.size() && std::equal(prefix.begin(), prefix.end(), bytes.begin());
}

std::vector<fs::path> suite_files(const fs::path& root) {
  std::vector<fs::path> out;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.path().extension() == ".mcap") out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace vireo::flightlog::testing
