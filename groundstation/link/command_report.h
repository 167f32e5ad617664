/// @file
/// The progress of one command the operator sent: sent, or not sent, then its outcome.
#pragma once

#include <QString>

#include <cstdint>

#include "protocol/schema.h"

namespace vireo::gslink {

struct CommandReport {
  enum class Status {
    not_sent,   ///< no agent heard yet, or not connected; `reason` says which
    sent,       ///< first copy on its way; retried until acked
    applied,    ///< the agent acked it as applied
    rejected,   ///< the agent refused it; `reason` is the agent's text
    timed_out,  ///< given up after the retries, or the agent restarted; `reason` says which
  };
  Status status = Status::not_sent;
  std::uint32_t command_id = 0;  ///< 0 when not sent
  protocol::CommandKind kind = protocol::CommandKind::set_health_rate;
  QString description;  ///< what the operator asked for, e.g. "set_health_rate 20 Hz"
  QString reason;
  int attempts = 0;  ///< copies sent, for outcomes
};

}  // namespace vireo::gslink
