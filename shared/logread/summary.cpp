#include "logread/summary.h"

#include <algorithm>
#include <charconv>
#include <limits>
#include <map>

namespace vireo::logread {
namespace {

struct Span {
  std::uint64_t count = 0;
  std::uint64_t first = std::numeric_limits<std::uint64_t>::max(), last = 0;
  void add(std::uint64_t t) {
    ++count;
    first = std::min(first, t);
    last = std::max(last, t);
  }
};

std::map<std::uint16_t, Span> spans_from_indexes(const Log& log,
                                                 std::vector<std::string>& problems) {
  std::map<std::uint16_t, Span> spans;
  for (const auto& chunk : log.summary().chunk_indexes) {
    for (const auto& [channel, offset] : chunk.message_index_offsets) {
      auto index = flightlog::read_message_index(log.bytes(), chunk, channel);
      if (!index) {
        problems.push_back(log.name() + ": " + index.error().message);
        continue;
      }
      for (const auto& [t, at] : index->log_time_ns_and_offset) spans[channel].add(t);
    }
  }
  return spans;
}

std::map<std::uint16_t, Span> spans_from_messages(const Log& log) {
  std::map<std::uint16_t, Span> spans;
  for (const auto& c : log.channels()) {
    log.for_each_message(c.id,
                         [&](const flightlog::MessageView& m) { spans[c.id].add(m.log_time_ns); });
  }
  return spans;
}

}  // namespace

Summary summarize(const Log& log) {
  Summary s;
  const auto spans = log.recovery() || log.summary().chunk_indexes.empty()
                         ? spans_from_messages(log)
                         : spans_from_indexes(log, s.problems);
  std::uint64_t start = std::numeric_limits<std::uint64_t>::max();
  for (const auto& c : log.channels()) {
    ChannelSummary cs;
    cs.id = c.id;
    cs.topic = c.topic;
    if (const auto* schema = log.schema_of(c)) cs.schema = schema->name;
    if (const auto it = spans.find(c.id); it != spans.end()) {
      cs.count = it->second.count;
      cs.first_ns = it->second.first;
      cs.last_ns = it->second.last;
      if (cs.count >= 2 && cs.last_ns > cs.first_ns) {
        cs.rate_hz =
            static_cast<double>(cs.count - 1) * 1e9 / static_cast<double>(cs.last_ns - cs.first_ns);
      }
      start = std::min(start, cs.first_ns);
      s.end_ns = std::max(s.end_ns, cs.last_ns);
      s.messages += cs.count;
    }
    s.channels.push_back(std::move(cs));
  }
  s.start_ns = s.messages > 0 ? start : 0;
  // The Statistics record counts what the writer wrote; the indexes what the file holds.
  if (const auto& stats = log.summary().statistics; stats && !log.recovery()) {
    for (const auto& c : s.channels) {
      const auto it = stats->channel_message_counts.find(c.id);
      const std::uint64_t said = it == stats->channel_message_counts.end() ? 0 : it->second;
      if (said != c.count && !log.summary().chunk_indexes.empty()) {
        s.problems.push_back(log.name() + ": the Statistics record counts " + std::to_string(said) +
                             " messages on " + c.topic + ", the message indexes " +
                             std::to_string(c.count));
      }
    }
  }
  return s;
}

bool parse_controller_name(const std::string& name, std::string& slot, std::uint64_t& version) {
  constexpr std::string_view kPrefix = "controllers/", kSuffix = ".json";
  std::string_view n = name;
  if (!n.starts_with(kPrefix) || !n.ends_with(kSuffix)) return false;
  n = n.substr(kPrefix.size(), n.size() - kPrefix.size() - kSuffix.size());
  const auto dot_v = n.rfind(".v");
  if (dot_v == std::string_view::npos || dot_v == 0) return false;
  const std::string_view digits = n.substr(dot_v + 2);
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), version);
  if (ec != std::errc() || end != digits.data() + digits.size() || digits.empty()) return false;
  slot = std::string(n.substr(0, dot_v));
  return true;
}

}  // namespace vireo::logread
