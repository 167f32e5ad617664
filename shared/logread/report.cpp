#include "logread/report.h"

#include <charconv>
#include <cinttypes>
#include <cstdio>
#include <ctime>
#include <map>

namespace vireo::logread {
namespace {

std::string format(const char* fmt, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

std::string seconds(std::uint64_t ns, std::uint64_t from) {
  return format("%.3f", static_cast<double>(ns - from) * 1e-9);
}

std::string channels_text(const Summary& s) {
  std::size_t topic_w = 5, schema_w = 6;
  for (const auto& c : s.channels) {
    topic_w = std::max(topic_w, c.topic.size());
    schema_w = std::max(schema_w, c.schema.size());
  }
  const int tw = static_cast<int>(topic_w), sw = static_cast<int>(schema_w);
  std::string out = format("channels: %zu, %" PRIu64 " messages\n", s.channels.size(), s.messages);
  out += format("  %-*s  %-*s  %10s  %9s  %10s  %10s\n", tw, "topic", sw, "schema", "messages",
                "rate [Hz]", "first [s]", "last [s]");
  for (const auto& c : s.channels) {
    out += format("  %-*s  %-*s  %10" PRIu64 "  %9.2f  %10s  %10s\n", tw, c.topic.c_str(), sw,
                  c.schema.c_str(), c.count, c.rate_hz,
                  c.count ? seconds(c.first_ns, s.start_ns).c_str() : "-",
                  c.count ? seconds(c.last_ns, s.start_ns).c_str() : "-");
  }
  return out;
}

std::string events_text(const Events& events, std::uint64_t start_ns, std::size_t first) {
  std::string out = format("events: %zu", events.events.size());
  std::map<std::string, int> kinds;
  for (const auto& e : events.events) ++kinds[e.kind];
  std::string sep = " (";
  for (const auto& [kind, n] : kinds) {
    out += sep + kind + " " + std::to_string(n);
    sep = ", ";
  }
  out += kinds.empty() ? "\n" : ")\n";
  for (std::size_t i = 0; i < events.events.size() && i < first; ++i) {
    out += "  " + event_line(events.events[i], start_ns) + "\n";
  }
  if (events.events.size() > first) {
    out += format("  ... %zu more (vireo-log events)\n", events.events.size() - first);
  }
  return out;
}

std::string attachments_text(const Log& log) {
  std::string controllers, others;
  for (const auto& a : log.attachments()) {
    std::string slot;
    std::uint64_t version = 0;
    if (parse_controller_name(a.name, slot, version)) {
      controllers += format("  %-8s v%-6" PRIu64 " %8" PRIu64 " B  %s\n", slot.c_str(), version,
                            a.size_bytes, a.name.c_str());
    } else {
      others +=
          format("  %s (%s, %" PRIu64 " B)\n", a.name.c_str(), a.media_type.c_str(), a.size_bytes);
    }
  }
  std::string out = "controllers:" + std::string(controllers.empty() ? " none\n" : "\n");
  out += controllers;
  if (!others.empty()) out += "other attachments:\n" + others;
  return out;
}

std::string metadata_text(const Log& log) {
  std::string out;
  if (log.metadata().empty()) return "metadata: none\n";
  for (const auto& m : log.metadata()) {
    out += "metadata \"" + m.name + "\":\n";
    for (const auto& [key, value] : m.metadata) {
      // Multi-line values (a camera's sensor YAML) are indented under their key.
      std::string v = " " + value;
      if (value.find('\n') != std::string::npos) {
        std::string indented = "\n";
        std::size_t start = 0;
        while (start < value.size()) {
          const auto end = value.find('\n', start);
          indented += "      " + value.substr(start, end - start) + "\n";
          start = end == std::string::npos ? value.size() : end + 1;
        }
        indented.pop_back();
        v = indented;
      }
      out += "  " + key + ":" + v + "\n";
    }
  }
  return out;
}

}  // namespace

std::string utc(std::uint64_t ns) {
  const auto secs = static_cast<std::time_t>(ns / 1'000'000'000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return format("%s.%09" PRIu64 "Z", buf, ns % 1'000'000'000);
}

std::string recovery_line(const Log& log) {
  const auto& r = log.recovery();
  if (!r) return "";
  return format("crashed or cut short: recovered %" PRIu64 " messages, %" PRIu64 " of %" PRIu64
                " bytes; reader: ",
                r->messages, r->complete_bytes, r->file_bytes) +
         r->reader_error;
}

std::string info_text(const Log& log, const Summary& s, const Events& events,
                      std::size_t first_events) {
  std::string out = format("file: %s (%zu bytes)\n", log.name().c_str(), log.bytes().size());
  if (log.recovery()) out += recovery_line(log) + "\n";
  if (s.messages > 0) {
    out += "start: " + utc(s.start_ns) + " (log time " + std::to_string(s.start_ns) + " ns)\n";
    out += "end: " + utc(s.end_ns) + " (log time " + std::to_string(s.end_ns) + " ns)\n";
    out += "duration: " + seconds(s.end_ns, s.start_ns) + " s\n";
  } else {
    out += "no messages\n";
  }
  out += channels_text(s);
  out += events_text(events, s.start_ns, first_events);
  out += attachments_text(log);
  out += metadata_text(log);
  for (const auto& p : s.problems) out += "problem: " + p + "\n";
  for (const auto& p : events.problems) out += "problem: " + p + "\n";
  return out;
}

std::string event_line(const Event& e, std::uint64_t start_ns) {
  std::string out = format("%10.3f s  ", static_cast<double>(e.log_time_ns - start_ns) * 1e-9);
  out += utc(e.log_time_ns) + "  " + e.kind;
  if (!e.text.empty()) out += "  \"" + e.text + "\"";
  for (const auto& [key, value] : e.fields) out += "  " + key + "=" + value;
  return out;
}

}  // namespace vireo::logread
