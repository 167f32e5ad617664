/// @file
/// The tracking commands as LinkWorker::sendCommand takes them: kind, encoded body and the words
/// the event log shows ("select_template cam_track frame 812: 301,220 36x36 px",
/// "release_template", "set_heading_control on").
#pragma once

#include <QString>

#include <cstdint>
#include <vector>

#include "protocol/schema.h"

namespace vireo::gstracking {

struct TrackingCommand {
  protocol::CommandKind kind = protocol::CommandKind::release_template;
  std::vector<std::uint8_t> body;
  QString description;
};

TrackingCommand select_command(const protocol::SelectTemplate& selection);
/// The agent wants an empty body (agent/runtime/agent.cpp: "release_template: takes no body").
TrackingCommand release_command();
TrackingCommand heading_command(bool enabled);

}  // namespace vireo::gstracking
