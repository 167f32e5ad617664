/// @file
/// Words for commands and their outcomes, for the event log.
#pragma once

#include <QString>

#include "link/command_report.h"
#include "protocol/schema.h"

namespace vireo::gslink {

/// "set_health_rate", "reset_link_stats".
QString command_kind_name(protocol::CommandKind kind);
/// "not sent", "sent", "applied", "rejected", "timed out".
QString status_name(CommandReport::Status status);
/// One event-log line: "command 3 set_health_rate 20 Hz: applied (1 attempt)",
/// "command 4 set_health_rate 500 Hz: rejected: set_health_rate: rate_hz 500.000000 outside 1..50".
QString describe(const CommandReport& report);

}  // namespace vireo::gslink
