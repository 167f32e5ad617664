/// @file
/// A flight recorded by the real agent, for replaying into the real ground station: runs
/// `vireo-agent --no-link --source sim --scenario manual --select ... --log FILE`, reads the log
/// with the product's reader (logread, logjson) and gives back what the link would have handed
/// the GUI, by log time: VehicleState at the link's 20 Hz (the log keeps the onboard 100 Hz),
/// every estimate, health, recording status, the thumbnails (decoded as the io thread does) and
/// the controller files that flew (the agent's --controllers files, checked by SHA-256 against
/// the health, as the tuner checks what get_controller sends). Header-only; for benchmarks.
#pragma once

#include <QCryptographicHash>
#include <QImage>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "link/thumbnail_frame.h"
#include "logjson/logjson.h"
#include "logread/events.h"
#include "logread/log.h"
#include "logread/mapped_file.h"
#include "protocol/controller_file.h"

namespace vireo::bench {

struct RecordedFlight {
  using What =
      std::variant<protocol::VehicleState, protocol::TrackingState, protocol::AttitudeEstimate,
                   protocol::StereoEstimate, protocol::AgentHealth, protocol::RecordingStatus,
                   gslink::ThumbnailFrame>;
  struct Item {
    std::int64_t t_ns;  ///< since the first item
    What what;
  };
  std::vector<Item> items;  ///< by time
  std::vector<protocol::ControllerFile> controllers;
  double seconds = 0;
};

namespace detail {

template <class T>
void read_channel(const logread::Log& log, const std::string& topic, std::int64_t min_gap_ns,
                  std::vector<std::pair<std::int64_t, RecordedFlight::What>>& out) {
  const flightlog::Channel* c = log.channel(topic);
  if (!c) throw std::runtime_error(log.name() + ": no channel " + topic);
  std::int64_t last = -min_gap_ns;
  log.for_each_message(c->id, [&](const flightlog::MessageView& m) {
    const auto t = static_cast<std::int64_t>(m.log_time_ns);
    if (t - last < min_gap_ns) return;
    auto json = logjson::Json::parse(m.data.begin(), m.data.end());
    auto v = logjson::from_json<T>(json);
    if (!v) throw std::runtime_error(topic + ": " + v.error());
    last = t;
    out.emplace_back(t, std::move(*v));
  });
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace detail

/// Records `seconds` of the manual scenario with a mark tracked from 0.5 s, into `dir`.
inline RecordedFlight record_flight(const std::string& agent, const std::string& controllers_dir,
                                    const std::filesystem::path& dir, double seconds) {
  const auto file = dir / "flight.mcap";
  const std::string cmd = agent + " --no-link --source sim --scenario manual --select " +
                          "cam_track:301,220,36,36@0.5 --duration " + std::to_string(seconds) +
                          " --controllers " + controllers_dir + " --log " + file.string() + " 2>" +
                          (dir / "agent.log").string();
  if (std::system(cmd.c_str()) != 0) {
    throw std::runtime_error("the agent failed: " + detail::read_text(dir / "agent.log"));
  }
  auto mapped = logread::map_file(file);
  if (!mapped) throw std::runtime_error(mapped.error());
  auto log = logread::Log::open(file.string(), mapped->bytes, mapped->owner);
  if (!log) throw std::runtime_error(log.error());

  std::vector<std::pair<std::int64_t, RecordedFlight::What>> all;
  detail::read_channel<protocol::VehicleState>(*log, "/vehicle_state", 49'000'000, all);
  detail::read_channel<protocol::TrackingState>(*log, "/tracking_state", 0, all);
  detail::read_channel<protocol::AttitudeEstimate>(*log, "/attitude_estimate", 0, all);
  detail::read_channel<protocol::StereoEstimate>(*log, "/stereo_estimate", 0, all);
  detail::read_channel<protocol::AgentHealth>(*log, "/agent_health", 0, all);
  detail::read_channel<protocol::RecordingStatus>(*log, "/recording_status", 0, all);
  std::uint64_t sequence = 0;
  logread::for_each_image(*log, [&](logread::Image&& image) {
    gslink::ThumbnailFrame f;
    f.image = QImage::fromData(image.data.data(), static_cast<int>(image.data.size()), "JPEG");
    f.info.camera = "cam_omni";  // the stream's default, which this flight keeps
    f.info.frame_sequence = ++sequence;
    f.info.full_width = 640;
    f.info.full_height = 480;
    f.info.width = static_cast<std::uint16_t>(f.image.width());
    f.info.height = static_cast<std::uint16_t>(f.image.height());
    f.info.jpeg_bytes = static_cast<std::uint32_t>(image.data.size());
    f.jpeg = std::make_shared<const std::vector<std::uint8_t>>(std::move(image.data));
    f.rtt_ms = 1;
    all.emplace_back(static_cast<std::int64_t>(image.log_time_ns), std::move(f));
  });
  std::stable_sort(all.begin(), all.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  RecordedFlight flight;
  const std::int64_t t0 = all.empty() ? 0 : all.front().first;
  for (auto& [t, what] : all) flight.items.push_back({t - t0, std::move(what)});
  flight.seconds = all.empty() ? 0 : static_cast<double>(all.back().first - t0) * 1e-9;

  // The files that flew: the agent's --controllers, each checked against the health's hash.
  const auto* health = flight.items.empty() ? nullptr : [&]() -> const protocol::AgentHealth* {
    for (const auto& item : flight.items) {
      if (const auto* h = std::get_if<protocol::AgentHealth>(&item.what)) return h;
    }
    return nullptr;
  }();
  if (!health) throw std::runtime_error("the flight has no health message");
  for (const protocol::ControllerStatus& c : health->controllers) {
    protocol::ControllerFile f;
    f.text = detail::read_text(std::filesystem::path(controllers_dir) / (c.slot + ".json"));
    const QByteArray sha =
        QCryptographicHash::hash(QByteArray::fromStdString(f.text), QCryptographicHash::Sha256);
    if (std::vector<std::uint8_t>(sha.begin(), sha.end()) != c.sha256) {
      throw std::runtime_error(c.slot + ": the file in " + controllers_dir +
                               " is not the one flown");
    }
    f.info = {c.slot, c.version, 1, c.sha256, {{c.version}}, 0};
    flight.controllers.push_back(std::move(f));
  }
  return flight;
}

}  // namespace vireo::bench
