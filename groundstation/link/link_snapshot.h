/// @file
/// What the link looks like at one instant, copied out of the io thread for the GUI.
#pragma once

#include <QString>

#include <cstdint>

#include "link/link.h"

namespace vireo::gslink {

/// One ~5 Hz sample of the ground station's link to its agent. A plain value: safe to copy
/// between threads.
struct LinkSnapshot {
  QString agent_text;               ///< the agent's address, "HOST:PORT"
  std::int64_t running_for_ms = 0;  ///< time since this link was (re)started
  std::uint16_t local_port = 0;     ///< our UDP port
  std::uint32_t own_session_id = 0;
  /// The agent as our Link sees it (the single fixed peer): heard/alive/confirmed, its session and
  /// vehicle id, and the receive statistics of what it sends us.
  link::PeerStatus agent;
  /// Rejections from addresses other than the agent (scans, strays, wrong keys).
  protocol::LinkStats::Snapshot unknown_sources;
  transport::TransportStats transport;
};

}  // namespace vireo::gslink
