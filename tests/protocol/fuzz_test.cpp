// Fuzz-style property test: random and mutated datagrams into open() and decode_payload().
// Never a crash, never a mutated datagram taken as authentic, every rejection with a known reason.

#include <gtest/gtest.h>

#include <array>
#include <map>
#include <random>
#include <set>

#include "protocol/codec.h"
#include "protocol/frame.h"
#include "protocol/random_fill.h"

namespace vireo::protocol {
namespace {

using testing::random_value;

Message random_message(std::mt19937_64& rng) {
  switch (rng() % 11) {
    case 0:
      return random_value<Heartbeat>(rng);
    case 1:
      return random_value<AgentHealth>(rng);
    case 2:
      return random_value<Command>(rng);
    case 3:
      return random_value<CommandAck>(rng);
    case 4:
      return random_value<VehicleState>(rng);
    case 5:
      return random_value<TrackingState>(rng);
    case 6:
      return random_value<AttitudeEstimate>(rng);
    case 7:
      return random_value<StereoEstimate>(rng);
    case 8:
      return random_value<RecordingStatus>(rng);
    case 9:
      return random_value<ProbationStatus>(rng);
    default:
      return random_value<Chunk>(rng);
  }
}

bool is_open_reason(DropReason r) {
  switch (r) {
    case DropReason::too_short:
    case DropReason::too_large:
    case DropReason::bad_magic:
    case DropReason::bad_version:
    case DropReason::bad_length:
    case DropReason::bad_tag:
    case DropReason::malformed_payload:  // authenticated, unknown sender role
      return true;
    default:
      return false;
  }
}

struct Tally {
  std::map<DropReason, int> open_rejects;
  std::map<DropReason, int> decode_rejects;
  int accepted = 0;
  int decoded = 0;
};

// Decodes whatever payload region the datagram claims to have, authenticated or not, so the
// decoder sees garbage too; a successful decode must re-encode to the same bytes (canonical).
void decode_anyway(std::span<const std::uint8_t> d, Tally& tally) {
  if (d.size() < kHeaderBytes + kTagBytes) return;
  const auto type = static_cast<MessageType>(d[3]);
  const auto payload = d.subspan(kHeaderBytes, d.size() - kHeaderBytes - kTagBytes);
  auto r = decode_payload(type, payload);
  if (r.ok()) {
    ++tally.decoded;
    const auto again = encode_payload(*r);
    ASSERT_EQ(again, std::vector<std::uint8_t>(payload.begin(), payload.end()));
  } else {
    ASSERT_TRUE(r.error() == DropReason::unknown_type || r.error() == DropReason::malformed_payload)
        << to_string(r.error());
    ++tally.decode_rejects[r.error()];
  }
}

TEST(Fuzz, RandomAndMutatedDatagramsAreNeverTakenForAuthentic) {
  std::mt19937_64 rng(0xF022);
  Key key{};
  for (auto& b : key) b = static_cast<std::uint8_t>(rng());
  const Authenticator auth(key);

  // A pool of valid datagrams with random messages and headers.
  std::vector<std::vector<std::uint8_t>> originals;
  std::set<std::string> original_set;  // as strings: GCC 12 warns wrongly on set<vector>
  std::vector<std::uint8_t> out, scratch;
  for (int i = 0; i < 400; ++i) {
    Header h;
    h.vehicle_id = static_cast<std::uint16_t>(rng());
    h.sender = static_cast<Role>(1 + rng() % 3);
    h.session_id = static_cast<std::uint32_t>(rng());
    h.seq = static_cast<std::uint32_t>(rng());
    h.send_time_ns = static_cast<std::int64_t>(rng());
    seal_message(h, random_message(rng), auth, out, scratch);
    originals.push_back(out);
    original_set.insert(std::string(out.begin(), out.end()));
  }

  constexpr int kDatagrams = 120000;
  Tally tally;
  int mutated_same_as_original = 0;
  for (int i = 0; i < kDatagrams; ++i) {
    std::vector<std::uint8_t> d;
    const auto& base = originals[rng() % originals.size()];
    const int kind = static_cast<int>(rng() % 10);
    switch (kind) {
      case 0: {  // random bytes of random length
        d.resize(rng() % 1600);
        for (auto& b : d) b = static_cast<std::uint8_t>(rng());
        break;
      }
      case 1: {  // random bytes behind a plausible header, so the tag check is reached
        d.resize(kHeaderBytes + kTagBytes + rng() % (kMaxPayloadBytes + 1));
        for (auto& b : d) b = static_cast<std::uint8_t>(rng());
        d[0] = 'V';
        d[1] = 'R';
        d[2] = kProtocolVersion;
        d[7] = 0;
        const auto len = static_cast<std::uint16_t>(d.size() - kHeaderBytes - kTagBytes);
        d[8] = static_cast<std::uint8_t>(len);
        d[9] = static_cast<std::uint8_t>(len >> 8);
        break;
      }
      case 2:
      case 3: {  // 1..8 random bit flips anywhere
        d = base;
        const int flips = 1 + static_cast<int>(rng() % 8);
        for (int f = 0; f < flips; ++f)
          d[rng() % d.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
        break;
      }
      case 4: {  // truncation
        d.assign(base.begin(), base.begin() + static_cast<std::ptrdiff_t>(rng() % base.size()));
        break;
      }
      case 5: {  // extension by random bytes
        d = base;
        const std::size_t extra = 1 + rng() % 64;
        for (std::size_t k = 0; k < extra; ++k) d.push_back(static_cast<std::uint8_t>(rng()));
        break;
      }
      case 6: {  // extension with the length field fixed up to match
        d = base;
        const std::size_t extra = 1 + rng() % 64;
        d.insert(d.end() - kTagBytes, extra, static_cast<std::uint8_t>(rng()));
        const auto len = static_cast<std::uint16_t>(d.size() - kHeaderBytes - kTagBytes);
        d[8] = static_cast<std::uint8_t>(len);
        d[9] = static_cast<std::uint8_t>(len >> 8);
        break;
      }
      case 7: {  // one header field set to a random value
        d = base;
        static constexpr std::array<std::pair<int, int>, 10> fields = {
            {{0, 2}, {2, 1}, {3, 1}, {4, 2}, {6, 1}, {7, 1}, {8, 2}, {10, 4}, {14, 4}, {18, 8}}};
        const auto [offset, size] = fields[rng() % fields.size()];
        for (int k = 0; k < size; ++k) d[offset + k] = static_cast<std::uint8_t>(rng());
        break;
      }
      case 8: {  // a valid payload of one message under another's header and tag
        const auto& other = originals[rng() % originals.size()];
        d = other;
        std::copy_n(base.begin(), kHeaderBytes, d.begin());
        const auto len = static_cast<std::uint16_t>(d.size() - kHeaderBytes - kTagBytes);
        d[8] = static_cast<std::uint8_t>(len);
        d[9] = static_cast<std::uint8_t>(len >> 8);
        break;
      }
      default: {  // unmutated: must be accepted
        d = base;
        break;
      }
    }
    const bool is_original = original_set.count(std::string(d.begin(), d.end())) > 0;
    if (kind != 9 && is_original) ++mutated_same_as_original;
    auto r = open(d, auth);
    if (r.ok()) {
      ASSERT_TRUE(is_original) << "mutation kind " << kind << " accepted as authentic";
      ++tally.accepted;
      auto m = decode_payload(r->header.type, r->payload);
      ASSERT_TRUE(m.ok()) << "an original failed to decode";
    } else {
      ASSERT_FALSE(is_original) << "an original was rejected: " << to_string(r.error());
      ASSERT_TRUE(is_open_reason(r.error())) << to_string(r.error());
      ++tally.open_rejects[r.error()];
    }
    decode_anyway(d, tally);
  }

  // Every path was exercised, and nearly everything mutated reached the tag check.
  EXPECT_GT(tally.accepted, kDatagrams / 12);
  EXPECT_GT(tally.open_rejects[DropReason::bad_tag], kDatagrams / 2);
  EXPECT_GT(tally.open_rejects[DropReason::too_short], 100);
  EXPECT_GT(tally.open_rejects[DropReason::too_large], 100);
  EXPECT_GT(tally.open_rejects[DropReason::bad_magic], 100);
  EXPECT_GT(tally.open_rejects[DropReason::bad_version], 100);
  EXPECT_GT(tally.open_rejects[DropReason::bad_length], 100);
  EXPECT_GT(tally.decoded, kDatagrams / 10);
  EXPECT_GT(tally.decode_rejects[DropReason::malformed_payload], 1000);
  EXPECT_GT(tally.decode_rejects[DropReason::unknown_type], 100);
  // Mutations that happen to give back an original (a field set to its own value) are rare.
  EXPECT_LT(mutated_same_as_original, 200);
}

TEST(Fuzz, MutatedPayloadsDecodeCanonicallyOrFailCleanly) {
  std::mt19937_64 rng(0xDEC0DE);
  int ok = 0, bad = 0;
  for (int i = 0; i < 100000; ++i) {
    const Message m = random_message(rng);
    auto bytes = encode_payload(m);
    switch (rng() % 4) {
      case 0:
        if (!bytes.empty())
          bytes[rng() % bytes.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
        break;
      case 1:
        if (!bytes.empty()) bytes[rng() % bytes.size()] = static_cast<std::uint8_t>(rng());
        break;
      case 2:
        bytes.resize(rng() % (bytes.size() + 8), 0xff);
        break;
      default:
        break;
    }
    const auto type = rng() % 8 == 0 ? static_cast<MessageType>(rng() % 8) : type_of(m);
    auto r = decode_payload(type, bytes);
    if (r.ok()) {
      ++ok;
      ASSERT_EQ(encode_payload(*r), bytes);
      ASSERT_EQ(type_of(*r), type);
    } else {
      ++bad;
      ASSERT_TRUE(r.error() == DropReason::malformed_payload ||
                  r.error() == DropReason::unknown_type);
    }
  }
  EXPECT_GT(ok, 20000);
  EXPECT_GT(bad, 20000);
}

}  // namespace
}  // namespace vireo::protocol
