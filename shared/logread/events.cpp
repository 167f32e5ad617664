#include "logread/events.h"

#include <nlohmann/json.hpp>

#include "recorder/log_records.h"

namespace vireo::logread {
namespace {

using Json = nlohmann::ordered_json;

Json parse(const flightlog::MessageView& m) {
  return Json::parse(m.data.begin(), m.data.end(), nullptr, false);
}

std::string where(const Log& log, const flightlog::Channel& c, const flightlog::MessageView& m) {
  return log.name() + ": " + c.topic + " sequence " + std::to_string(m.sequence) + " (log time " +
         std::to_string(m.log_time_ns) + " ns)";
}

}  // namespace

Events read_events(const Log& log) {
  Events out;
  const flightlog::Channel* channel = log.channel(recorder::kEventsTopic);
  if (!channel) return out;
  auto unread = log.for_each_message(channel->id, [&](const flightlog::MessageView& m) {
    const Json j = parse(m);
    if (!j.is_object() || !j.contains("kind") || !j["kind"].is_string()) {
      out.problems.push_back(where(log, *channel, m) + ": not an event");
      return;
    }
    Event e;
    e.log_time_ns = m.log_time_ns;
    for (const auto& [key, value] : j.items()) {
      if (key == "kind" || key == "text") {
        (key == "kind" ? e.kind : e.text) = value.is_string() ? value.get<std::string>() : "";
      } else if (value.is_string() && !value.get<std::string>().empty()) {
        e.fields.emplace_back(key, value.get<std::string>());
      } else if (value.is_number() && value != 0) {
        e.fields.emplace_back(key, value.dump());
      } else if (!value.is_string() && !value.is_number() && !value.is_null()) {
        e.fields.emplace_back(key, value.dump());
      }
    }
    out.events.push_back(std::move(e));
  });
  out.problems.insert(out.problems.end(), unread.begin(), unread.end());
  return out;
}

std::vector<std::string> for_each_image(const Log& log, const std::function<void(Image&&)>& fn) {
  std::vector<std::string> problems;
  for (const auto& c : log.channels()) {
    const auto* schema = log.schema_of(c);
    if (!schema || schema->name != recorder::kCompressedImageSchema) continue;
    auto more = log.for_each_message(c.id, [&](const flightlog::MessageView& m) {
      const Json j = parse(m);
      Image image;
      image.topic = c.topic;
      image.log_time_ns = m.log_time_ns;
      if (!j.is_object() || !j.contains("data") || !j["data"].is_string() ||
          !j.contains("format") || !j["format"].is_string()) {
        problems.push_back(where(log, c, m) + ": not a foxglove.CompressedImage");
        return;
      }
      image.format = j["format"].get<std::string>();
      if (!recorder::base64_decode(j["data"].get<std::string>(), image.data)) {
        problems.push_back(where(log, c, m) + ": data is not base64");
        return;
      }
      fn(std::move(image));
    });
    problems.insert(problems.end(), more.begin(), more.end());
  }
  return problems;
}

}  // namespace vireo::logread
