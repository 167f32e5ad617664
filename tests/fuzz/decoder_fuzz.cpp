// vireo-fuzz-decoder: libFuzzer target for everything a received datagram goes through before the
// link acts on it: open (size, magic, version, length, HMAC), decode_payload for every message
// type, command bodies, and chunk reassembly with its memory bounds.
//
// Each input is used four ways: as a datagram through open() with the fixed key; as a datagram
// whose payload is decoded even when the tag is wrong (mutations rarely keep it valid, and the
// decoder must see mutated payloads of every type); as a bare payload of every message type; and
// as a sequence of chunk payloads ([u8 ms to wait][u16 length][payload]...) fed to a fresh
// reassembler, so that interleaved, duplicated, inconsistent and timed-out sets are explored.
//
// Oracles besides ASan and UBSan: a payload that decodes re-encodes to exactly the same bytes
// (the encoding is canonical), decode errors are only the decoder's own reasons, and the
// reassembler never holds more than its limits nor delivers a transfer of the wrong size.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>

#include "fuzz/fuzz_key.h"
#include "protocol/chunking.h"
#include "protocol/codec.h"
#include "protocol/frame.h"

namespace {

using namespace vireo::protocol;

constexpr ReassemblyLimits kLimits{64u << 10, 4, 100'000'000};

[[noreturn]] void fail() {
  std::abort();
}

void add_chunk(Reassembler& r, const Chunk& c, std::int64_t now_ns) {
  auto done = r.add(c, now_ns);
  if (done && (done->data.size() != c.total_bytes || done->transfer_id != c.transfer_id)) fail();
  if (r.bytes_in_flight() > kLimits.max_bytes_in_flight) fail();
  if (r.transfers_in_flight() > kLimits.max_transfers_in_flight) fail();
}

void decode_everything(MessageType type, std::span<const std::uint8_t> payload, Reassembler& r) {
  auto decoded = decode_payload(type, payload);
  if (!decoded) {
    const DropReason why = decoded.error();
    if (why != DropReason::unknown_type && why != DropReason::malformed_payload) fail();
    return;
  }
  const Message& m = decoded.value();
  if (type_of(m) != type) fail();
  // Canonical encoding: what decoded must encode back to the very same bytes.
  const std::vector<std::uint8_t> again = encode_payload(m);
  if (again.size() != payload.size() || !std::equal(again.begin(), again.end(), payload.begin())) {
    fail();
  }
  if (const auto* c = std::get_if<Command>(&m)) (void)decode_struct<SetHealthRate>(c->body);
  if (const auto* chunk = std::get_if<Chunk>(&m)) add_chunk(r, *chunk, 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Authenticator auth(vireo::fuzz::fuzz_key());
  const std::span<const std::uint8_t> in(data, size);
  Reassembler reassembler(kLimits);

  // The receive path as the link runs it.
  auto opened = open(in, auth);
  if (opened) {
    decode_everything(opened->header.type, opened->payload, reassembler);
  } else if (size >= kHeaderBytes + kTagBytes) {
    decode_everything(static_cast<MessageType>(data[3]),
                      in.subspan(kHeaderBytes, size - kHeaderBytes - kTagBytes), reassembler);
  }
  // The raw input as a payload of each type, and of types this version does not know.
  for (int t = 0; t <= 6; ++t) decode_everything(static_cast<MessageType>(t), in, reassembler);
  decode_everything(static_cast<MessageType>(255), in, reassembler);

  // The input as a sequence of chunk payloads for one reassembler.
  Reassembler sequence(kLimits);
  std::int64_t now_ns = 0;
  std::size_t pos = 0;
  while (size - pos >= 3) {
    now_ns += std::int64_t{data[pos]} * 1'000'000;
    std::uint16_t n = 0;
    std::memcpy(&n, data + pos + 1, 2);
    pos += 3;
    n = static_cast<std::uint16_t>(std::min<std::size_t>(n, size - pos));
    if (auto c = decode_struct<Chunk>(in.subspan(pos, n))) add_chunk(sequence, c.value(), now_ns);
    pos += n;
  }
  return 0;
}
