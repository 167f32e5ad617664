/// @file
/// One datagram = header | payload | HMAC-SHA256 tag over header and payload.
///
///   offset  size  field
///        0     2  magic "VR"
///        2     1  protocol version
///        3     1  message type
///        4     2  vehicle id
///        6     1  sender role
///        7     1  flags (0)
///        8     2  payload length in bytes
///       10     4  sender session id (random per process start, never 0)
///       14     4  sequence number (per sender session and destination, from 1)
///       18     8  send time, sender's system clock, ns since the Unix epoch
///       26     n  payload
///     26+n    32  tag
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "protocol/auth.h"
#include "protocol/codec.h"
#include "protocol/schema.h"

namespace vireo::protocol {

inline constexpr std::size_t kHeaderBytes = 26;
inline constexpr std::size_t kMaxPayloadBytes = kMaxDatagramBytes - kHeaderBytes - kTagBytes;

struct Header {
  MessageType type = MessageType::heartbeat;
  std::uint16_t vehicle_id = 0;
  Role sender = Role::agent;
  std::uint32_t session_id = 0;
  std::uint32_t seq = 0;
  std::int64_t send_time_ns = 0;
  bool operator==(const Header&) const = default;
};

/// Writes header, payload and tag to `out` (cleared first).
/// Precondition: payload.size() <= kMaxPayloadBytes.
void seal(const Header& h, std::span<const std::uint8_t> payload, const Authenticator& auth,
          std::vector<std::uint8_t>& out);

struct Opened {
  Header header;
  std::span<const std::uint8_t> payload;  ///< points into the datagram
};

/// Checks size, magic, version, length and tag, in that order. The payload is not decoded.
base::Result<Opened, DropReason> open(std::span<const std::uint8_t> datagram,
                                      const Authenticator& auth);

/// Encodes a message and seals it; the header's type is taken from the message.
void seal_message(Header h, const Message& m, const Authenticator& auth,
                  std::vector<std::uint8_t>& out, std::vector<std::uint8_t>& scratch);

}  // namespace vireo::protocol
