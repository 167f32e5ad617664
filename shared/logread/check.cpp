#include "logread/check.h"

#include <map>

#include <nlohmann/json.hpp>

#include "flightlog/bytes.h"
#include "flightlog/indexed_reader.h"
#include "flightlog/stream_reader.h"
#include "flightlog/summary_reader.h"
#include "flightlog/walk.h"
#include "logread/schema_check.h"

namespace vireo::logread {
namespace {

using Json = nlohmann::ordered_json;
constexpr std::uint64_t kDataEndRecordBytes = 1 + 8 + 4;

class Checker {
 public:
  Checker(const std::string& name, std::span<const std::uint8_t> bytes)
      : name_(name), bytes_(bytes) {}

  CheckReport run() {
    const flightlog::StreamedFile streamed = flightlog::read_streamed(bytes_);
    std::uint64_t streamed_messages = 0;
    for (const auto& r : streamed.records) {
      streamed_messages += std::holds_alternative<flightlog::Message>(r);
    }
    auto summary = flightlog::read_summary(bytes_);
    if (streamed.error) streamed_error_ = streamed.error->message;
    if (streamed.error && summary) {
      problem("streamed reader: " + streamed.error->message);
    } else if (streamed.error) {
      // The words of `vireo-log info` (report.h, recovery_line).
      problem("crashed or cut short: recovered " + std::to_string(streamed_messages) +
              " messages, " + std::to_string(streamed.complete_bytes) + " of " +
              std::to_string(bytes_.size()) + " bytes; reader: " + streamed.error->message);
    }
    if (summary) {
      check_indexed(*summary, streamed_messages, !streamed.error);
    } else {
      // No summary to go by: what the streamed reader read is all there is.
      if (!streamed.error) problem("summary: " + summary.error().message);
      for (const auto& r : streamed.records) take(r);
      for (const auto& r : streamed.records) {
        if (const auto* m = std::get_if<flightlog::Message>(&r)) {
          check_message({m->channel_id, m->sequence, m->log_time_ns, m->data});
        }
      }
    }
    return std::move(report_);
  }

 private:
  void problem(const std::string& what) { report_.problems.push_back(name_ + ": " + what); }

  void take(const flightlog::Record& r) {
    if (const auto* s = std::get_if<flightlog::Schema>(&r)) add_schema(*s);
    if (const auto* c = std::get_if<flightlog::Channel>(&r)) add_channel(*c);
  }
  void add_schema(const flightlog::Schema& s) {
    if (s.encoding != "jsonschema") return;
    Json j = Json::parse(s.data.begin(), s.data.end(), nullptr, false);
    if (j.is_discarded()) {
      problem("schema '" + s.name + "' is not JSON");
      return;
    }
    schemas_[s.id] = std::move(j);
  }
  void add_channel(const flightlog::Channel& c) {
    if (channels_.emplace(c.id, c).second) ++report_.channels;
  }

  void check_indexed(const flightlog::FileSummary& summary, std::uint64_t streamed_messages,
                     bool streamed_whole) {
    for (const auto& s : summary.schemas) add_schema(s);
    for (const auto& c : summary.channels) add_channel(c);
    check_data_crc(summary);
    for (const auto& a : summary.attachment_indexes) {
      auto record = flightlog::read_record_at(bytes_, a.offset);
      if (!record) problem("attachment '" + a.name + "': " + record.error().message);
    }
    std::uint64_t indexed_messages = 0;
    for (const auto& index : summary.chunk_indexes) {
      ++report_.chunks;
      auto records = flightlog::read_chunk_at(bytes_, index);
      if (!records) {
        problem(records.error().message);
        continue;
      }
      indexed_messages += check_chunk(index, *records);
    }
    auto indexed = flightlog::read_indexed(bytes_);
    if (!indexed) {
      problem("indexed reader: " + indexed.error().message);
    } else if (streamed_whole && indexed->messages.size() != streamed_messages) {
      problem("the readers disagree: indexed " + std::to_string(indexed->messages.size()) +
              " messages, streamed " + std::to_string(streamed_messages));
    }
    if (summary.statistics && summary.statistics->message_count != indexed_messages) {
      problem("Statistics record says " + std::to_string(summary.statistics->message_count) +
              " messages, the chunks hold " + std::to_string(indexed_messages));
    }
  }

  void check_data_crc(const flightlog::FileSummary&) {
    // The DataEnd record lies right before the summary; its CRC covers everything before it.
    size_t footer_pos = bytes_.size() - 8 - 29;
    auto footer = flightlog::read_record_at(bytes_, footer_pos);
    if (!footer || !std::holds_alternative<flightlog::Footer>(*footer)) return;
    const std::uint64_t start = std::get<flightlog::Footer>(*footer).summary_start;
    if (start < kDataEndRecordBytes + 8) return;
    auto end = flightlog::read_record_at(bytes_, start - kDataEndRecordBytes);
    if (!end || !std::holds_alternative<flightlog::DataEnd>(*end)) {
      problem("no DataEnd record before the summary at " + std::to_string(start));
      return;
    }
    const std::uint32_t want = std::get<flightlog::DataEnd>(*end).data_section_crc;
    const std::uint32_t crc = flightlog::crc32_of(bytes_.first(start - kDataEndRecordBytes));
    const std::string what = "offset " + std::to_string(start - kDataEndRecordBytes) +
                             ": DataEnd record: data_section_crc " + std::to_string(want) +
                             " does not match the data section (" + std::to_string(crc) + ")";
    // The streamed reader stops at this very problem when nothing before it is wrong.
    if (want != 0 && crc != want && what != streamed_error_) problem(what);
  }

  std::uint64_t check_chunk(const flightlog::ChunkIndex& index, std::span<const std::uint8_t> in) {
    std::uint64_t messages = 0;
    std::size_t pos = 0;
    while (pos < in.size()) {
      auto framed = flightlog::next_framed(in, pos, 0, "chunk");
      if (!framed) {
        problem("chunk at " + std::to_string(index.chunk_start_offset) + ": records at " +
                framed.error().message);
        break;
      }
      flightlog::MessageView view;
      if (framed->opcode == static_cast<std::uint8_t>(flightlog::Opcode::kMessage) &&
          flightlog::view_message(framed->content, view)) {
        ++messages;
        check_message(view);
      }
    }
    return messages;
  }

  void check_message(const flightlog::MessageView& m) {
    ++report_.messages;
    const auto channel = channels_.find(m.channel_id);
    const std::string where = "message on channel " + std::to_string(m.channel_id);
    if (channel == channels_.end()) {
      problem(where + " (sequence " + std::to_string(m.sequence) + "): no such channel");
      return;
    }
    const std::string at = channel->second.topic + " sequence " + std::to_string(m.sequence) +
                           " (log time " + std::to_string(m.log_time_ns) + " ns): ";
    if (m.log_time_ns == 0) problem(at + "log time 0");
    if (channel->second.message_encoding != "json") return;
    const Json j = Json::parse(m.data.begin(), m.data.end(), nullptr, false);
    if (j.is_discarded()) {
      problem(at + "not JSON");
      return;
    }
    const auto schema = schemas_.find(channel->second.schema_id);
    if (schema == schemas_.end()) return;
    for (const std::string& p : schema_problems(j, schema->second)) problem(at + p);
  }

  const std::string& name_;
  std::span<const std::uint8_t> bytes_;
  std::map<std::uint16_t, Json> schemas_;
  std::map<std::uint16_t, flightlog::Channel> channels_;
  std::string streamed_error_;
  CheckReport report_;
};

}  // namespace

CheckReport check_log(const std::string& name, std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) return {{name + ": empty file (not MCAP)"}, 0, 0, 0};
  return Checker(name, bytes).run();
}

}  // namespace vireo::logread
