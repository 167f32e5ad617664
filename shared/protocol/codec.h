/// @file
/// Message payloads to bytes and back. Pure functions, no I/O.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "base/result.h"
#include "protocol/schema.h"

namespace vireo::protocol {

/// Why a datagram was dropped. Codes are part of the protocol (they travel in LinkCounters).
enum class DropReason : std::uint8_t {
  too_short = 1,           ///< shorter than header + tag
  too_large = 2,           ///< longer than kMaxDatagramBytes
  bad_magic = 3,           ///< not a Vireo datagram
  bad_version = 4,         ///< another protocol version
  bad_length = 5,          ///< header length disagrees with the datagram size, or reserved bits set
  bad_tag = 6,             ///< HMAC mismatch: wrong key or tampered
  duplicate = 7,           ///< sequence number already accepted
  replayed = 8,            ///< too old for the replay window, or an older session of a known peer
  unknown_type = 9,        ///< message type this version does not know
  malformed_payload = 10,  ///< payload does not decode (bounds, enum values, trailing bytes)
  wrong_role = 11,         ///< a message this receiver does not take from that sender
  unknown_peer = 12,       ///< authenticated, but from an address this end does not talk to
};
inline constexpr int kDropReasonCount = 12;
const char* to_string(DropReason r);

MessageType type_of(const Message& m);

/// Appends the payload encoding of `m` to `out`.
void encode_payload(const Message& m, std::vector<std::uint8_t>& out);
std::vector<std::uint8_t> encode_payload(const Message& m);

/// Decodes a payload of the given type; fails with unknown_type or malformed_payload.
base::Result<Message, DropReason> decode_payload(MessageType type,
                                                 std::span<const std::uint8_t> payload);

/// Encodes/decodes any visitable struct on its own (command bodies).
template <class T>
std::vector<std::uint8_t> encode_struct(const T& value);
template <class T>
base::Result<T, DropReason> decode_struct(std::span<const std::uint8_t> bytes);

}  // namespace vireo::protocol

#include "protocol/wire.h"

namespace vireo::protocol {

template <class T>
std::vector<std::uint8_t> encode_struct(const T& value) {
  std::vector<std::uint8_t> out;
  // Also keeps GCC 12 from a false stringop-overflow warning on growing an empty vector.
  out.reserve(64);
  Writer w(out);
  w.put(value);
  return out;
}

template <class T>
base::Result<T, DropReason> decode_struct(std::span<const std::uint8_t> bytes) {
  T value{};
  Reader r(bytes);
  r.get(value);
  if (!r.ok() || !r.at_end()) return DropReason::malformed_payload;
  return value;
}

}  // namespace vireo::protocol
