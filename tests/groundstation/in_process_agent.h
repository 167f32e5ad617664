/// @file
/// An agent-side Link on its own io thread, for GUI tests: answers heartbeats like vireo-agent
/// and sends AgentHealth at 10 Hz to every live peer. Stopping it and starting another on the
/// same port looks like an agent restart (a new session) to the ground station.
#pragma once

#include <cstdint>
#include <memory>

#include "protocol/auth.h"

namespace vireo::gstest {

class InProcessAgent {
 public:
  /// Binds 127.0.0.1:`port` (0 = any free port) and starts. Throws if the port cannot be bound.
  InProcessAgent(const protocol::Key& key, std::uint16_t port);
  /// Stops the link, closes the socket and joins the io thread.
  ~InProcessAgent();
  InProcessAgent(const InProcessAgent&) = delete;
  InProcessAgent& operator=(const InProcessAgent&) = delete;

  std::uint16_t port() const { return port_; }
  std::uint32_t session_id() const { return session_id_; }

 private:
  struct State;
  std::unique_ptr<State> s_;
  std::uint16_t port_ = 0;
  std::uint32_t session_id_ = 0;
};

}  // namespace vireo::gstest
