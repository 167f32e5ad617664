/// @file
/// The agent's side of the link (link/link.h): the session with the ground stations, opened from
/// --listen, --gs and the key; the operator's commands, applied here and acknowledged with "" or
/// the reason they were refused; controller files received as transfers, kept until a
/// set_controller names one; what the agent sends; and the link's counters at the end of a run.
///
/// Thread-safety: open() runs on the agent's main thread before the I/O thread starts, and
/// log_summary() after it ended; everything else runs on the I/O thread (the io_context's), where
/// the link calls back with commands and transfers.
#pragma once

#include <boost/asio/io_context.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "base/result.h"
#include "control/controller_set.h"
#include "link/link.h"
#include "protocol/auth.h"
#include "protocol/schema.h"
#include "runtime/options.h"
#include "runtime/probation_watch.h"
#include "runtime/telemetry.h"
#include "runtime/telemetry_publisher.h"
#include "runtime/vision_loops.h"

namespace vireo::runtime {

class AgentLink {
 public:
  /// What the operator's commands act on; each outlives the link.
  struct Targets {
    TelemetryPublisher& publisher;        ///< set_health_rate
    Telemetry& telemetry;                 ///< set_thumbnails
    const VisionLoops& loops;             ///< select_template, release_template, heading control
    control::ControllerSet& controllers;  ///< set_controller, rollback_controller, get_controller
    ProbationWatch& probation;            ///< set_controller's probation
  };
  using Log = std::function<void(const std::string&)>;

  /// Listens on --listen, knows the --gs peers, and starts the session; logs where it listens.
  /// On failure logs why and gives the exit code: 2 for a bad endpoint, 1 when it cannot listen.
  static base::Result<std::unique_ptr<AgentLink>, int> open(boost::asio::io_context& io,
                                                            const AgentOptions& options,
                                                            const protocol::Key& key,
                                                            Targets targets, Log log);
  ~AgentLink();

  /// Every command the link let through (authenticated, fresh, for this session), with what
  /// came of it: "" when applied, else the reason it was refused.
  std::function<void(const protocol::Command&, const std::string&)> on_command_done;

  /// To every live peer.
  void broadcast(const protocol::Message& m);
  void broadcast_transfer(protocol::ContentKind content, const std::vector<std::uint8_t>& data);
  /// To every live peer, each with its own link counters, and the count of commands applied.
  void send_health(protocol::AgentHealth h);
  void stop();
  std::uint32_t commands_applied() const { return commands_applied_; }
  /// Each peer ("ground_station 10.0.0.2:47801") and whether it is heard now.
  std::vector<std::pair<std::string, bool>> peer_liveness() const;
  /// The link counters as the first live ground station's health carries them (none: zeros).
  protocol::LinkCounters first_live_peer_counters() const;
  /// What the link saw, one line per peer, unknown sources and the socket: every datagram that
  /// reached the socket is in one of these lines.
  void log_summary() const;

 private:
  AgentLink(Targets targets, Log log);
  std::string apply(const protocol::Command& c);
  std::string apply_one(const protocol::Command& c);
  std::string apply_controller(const protocol::SetController& c);
  std::string rollback_controller(const protocol::RollbackController& c);
  std::string get_controller(const protocol::GetController& c);
  void keep_transfer(const protocol::Transfer& t);

  Targets targets_;
  Log log_;
  std::unique_ptr<link::Link> link_;
  link::Endpoint requester_;  ///< who sent the command being applied
  std::uint32_t commands_applied_ = 0;
  /// Controller files received as transfers, newest last; set_controller names one by its
  /// SHA-256.
  struct ReceivedFile {
    control::Sha256 sha256;
    std::uint32_t transfer_id;
    std::string text;
  };
  std::vector<ReceivedFile> received_files_;
};

}  // namespace vireo::runtime
