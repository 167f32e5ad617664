/// @file
/// Where the ground station connects to and with which key, checked before anything starts.
#pragma once

#include <QString>

#include "base/result.h"
#include "protocol/auth.h"
#include "transport/transport.h"

namespace vireo::gslink {

/// A validated connection target: the agent's UDP endpoint and the pre-shared key.
struct LinkTarget {
  transport::Endpoint agent;
  protocol::Key key{};
  QString agent_text;  ///< as the user typed it ("127.0.0.1:47800")
  QString key_file;
};

/// Parses `agent_text` (transport::parse_endpoint; resolves names, so it may block briefly) and
/// loads `key_file` (protocol::load_key_file). On failure returns the text of whichever failed
/// first, as those functions word it, ready to show to the user.
base::Result<LinkTarget, QString> resolve_target(const QString& agent_text,
                                                 const QString& key_file);

/// "HOST:PORT" of an endpoint ("[::1]:PORT" for IPv6).
QString endpoint_text(const transport::Endpoint& e);

}  // namespace vireo::gslink
