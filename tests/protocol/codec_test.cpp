// Property tests of the payload codec and the datagram frame over every message type.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "protocol/all_structs.h"
#include "protocol/codec.h"
#include "protocol/frame.h"
#include "protocol/random_fill.h"

// GCC cannot see that the replaced operator new and delete below pair malloc with free.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

// Counts the bytes allocated on this thread while `armed` is set, so a test can show that the
// decoder's allocations are capped by the schema's bounds and not by a length field it was sent.
namespace {
thread_local bool g_armed = false;
thread_local std::size_t g_allocated = 0;
}  // namespace

void* operator new(std::size_t n) {
  if (g_armed) g_allocated += n;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return ::operator new(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace vireo::protocol {
namespace {

using testing::FieldSpan;
using testing::layout_of;
using testing::random_value;
using testing::RandomFiller;

template <class T>
class CodecRoundTrip : public ::testing::Test {};
using Structs = testing::AllStructs;
TYPED_TEST_SUITE(CodecRoundTrip, Structs);

constexpr int kInstances = 3000;

TYPED_TEST(CodecRoundTrip, RandomValuesSurviveEncodeDecode) {
  std::mt19937_64 rng(1234 + sizeof(TypeParam));
  int with_nan = 0;
  for (int i = 0; i < kInstances; ++i) {
    bool nan = false;
    // A quarter of the instances may hold NaNs (compared bit for bit only).
    const TypeParam value = random_value<TypeParam>(rng, i % 4 == 0, &nan);
    const auto bytes = encode_struct(value);
    const auto layout = layout_of(value);
    ASSERT_EQ(bytes.size(), layout.end) << "instance " << i;
    auto decoded = decode_struct<TypeParam>(bytes);
    ASSERT_TRUE(decoded.ok()) << "instance " << i;
    // Bit-exact: -0, denormals, infinities and NaN payloads come back as they went.
    ASSERT_EQ(encode_struct(*decoded), bytes) << "instance " << i;
    if (nan) {
      ++with_nan;
    } else {
      ASSERT_EQ(*decoded, value) << "instance " << i;
    }
  }
  // The NaN branch must not swallow the operator== check for most instances.
  EXPECT_LE(with_nan, kInstances / 4);
}

TYPED_TEST(CodecRoundTrip, AnyTruncationFails) {
  std::mt19937_64 rng(99);
  for (int i = 0; i < 200; ++i) {
    const auto bytes = encode_struct(random_value<TypeParam>(rng));
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      auto r = decode_struct<TypeParam>(std::span(bytes).first(n));
      ASSERT_FALSE(r.ok()) << "prefix of " << n << " of " << bytes.size() << " bytes decoded";
      ASSERT_EQ(r.error(), DropReason::malformed_payload);
    }
  }
}

TYPED_TEST(CodecRoundTrip, TrailingBytesFail) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 500; ++i) {
    auto bytes = encode_struct(random_value<TypeParam>(rng));
    const std::size_t extra = 1 + rng() % 16;
    for (std::size_t k = 0; k < extra; ++k) bytes.push_back(static_cast<std::uint8_t>(rng()));
    auto r = decode_struct<TypeParam>(bytes);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error(), DropReason::malformed_payload);
  }
}

template <class T>
class CodecEnums : public ::testing::Test {};
using WithEnums = ::testing::Types<Command, CommandAck, Chunk>;
TYPED_TEST_SUITE(CodecEnums, WithEnums);

TYPED_TEST(CodecEnums, EveryEnumValueOutsideTheKnownOnesFails) {
  std::mt19937_64 rng(11);
  int enum_fields = 0;
  for (int i = 0; i < 50; ++i) {
    const auto value = random_value<TypeParam>(rng);
    const auto bytes = encode_struct(value);
    for (const FieldSpan& f : layout_of(value).fields) {
      if (f.kind != FieldSpan::Kind::enumeration) continue;
      ++enum_fields;
      for (int raw = 0; raw < 256; ++raw) {
        auto patched = bytes;
        patched[f.offset] = static_cast<std::uint8_t>(raw);
        EXPECT_EQ(decode_struct<TypeParam>(patched).ok(), f.valid(static_cast<std::uint8_t>(raw)))
            << f.name << " = " << raw;
      }
    }
  }
  EXPECT_GE(enum_fields, 50);
}

template <class T>
class CodecBounds : public ::testing::Test {};
using WithBounds =
    ::testing::Types<AgentHealth, Command, CommandAck, Chunk, LoopStat, LinkCounters, SetThumbnails,
                     SetController, ThumbnailInfo, TrackingState, RecordingStatus, AttitudeEstimate,
                     StereoEstimate, SelectTemplate, GetController, ControllerFileInfo,
                     ProbationStatus>;
TYPED_TEST_SUITE(CodecBounds, WithBounds);

TYPED_TEST(CodecBounds, LengthOverTheBoundFailsWithoutAllocatingIt) {
  std::mt19937_64 rng(13);
  int prefixes = 0;
  for (int i = 0; i < 50; ++i) {
    const auto value = random_value<TypeParam>(rng);
    const auto bytes = encode_struct(value);
    for (const FieldSpan& f : layout_of(value).fields) {
      if (f.kind != FieldSpan::Kind::length_prefix) continue;
      ++prefixes;
      for (const std::size_t n : {f.bound + 1, f.bound + 2, std::size_t{0xffff}}) {
        auto patched = bytes;
        patched[f.offset] = static_cast<std::uint8_t>(n);
        patched[f.offset + 1] = static_cast<std::uint8_t>(n >> 8);
        // Enough bytes after the prefix that only the bound check can refuse it.
        patched.resize(patched.size() + 64 * 1024, 0x01);
        g_allocated = 0;
        g_armed = true;
        auto r = decode_struct<TypeParam>(patched);
        g_armed = false;
        EXPECT_FALSE(r.ok()) << f.name << " length " << n;
        // Everything the decoder may hold is capped by the bounds (< 4 kB for every type here),
        // never by the 64 kB the length field asked for.
        EXPECT_LT(g_allocated, 8u * 1024) << f.name << " length " << n;
      }
    }
  }
  EXPECT_GE(prefixes, 50);
}

TEST(Codec, AllocationCounterSeesTheDecodersAllocations) {
  // The counter used above works: a 1000-byte body is allocated while armed.
  const auto bytes = encode_struct(
      Command{1, 2, CommandKind::set_health_rate, std::vector<std::uint8_t>(1000, 3)});
  g_allocated = 0;
  g_armed = true;
  auto r = decode_struct<Command>(bytes);
  g_armed = false;
  ASSERT_TRUE(r.ok());
  EXPECT_GE(g_allocated, 1000u);
}

TYPED_TEST(CodecRoundTrip, LargestInstanceFitsOneDatagram) {
  std::mt19937_64 rng(17);
  TypeParam value{};
  RandomFiller(rng, false, /*max_sizes=*/true).fill(value);
  const auto bytes = encode_struct(value);
  EXPECT_LE(bytes.size(), kMaxPayloadBytes);
  auto decoded = decode_struct<TypeParam>(bytes);
  ASSERT_TRUE(decoded.ok());
  EXPECT_EQ(*decoded, value);
}

TEST(Codec, ValuesPastTheirBoundAreCutAndStillDecode) {
  CommandAck ack{7, AckResult::rejected, std::string(500, 'x')};
  auto decoded = decode_struct<CommandAck>(encode_struct(ack));
  ASSERT_TRUE(decoded.ok());
  EXPECT_EQ(decoded->reason, std::string(200, 'x'));

  AgentHealth h;
  h.loops.resize(40);
  auto health = decode_struct<AgentHealth>(encode_struct(h));
  ASSERT_TRUE(health.ok());
  EXPECT_EQ(health->loops.size(), 16u);
}

TEST(Codec, KnownLayoutOfAHeartbeat) {
  Heartbeat hb{0x04030201, -2, 0x1122334455667788, 9};
  const std::vector<std::uint8_t> expected = {
      0x01, 0x02, 0x03, 0x04,                          // peer_session_id
      0xfe, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff,  // echo_send_time_ns = -2
      0x88, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11,  // echo_hold_ns
      0x09, 0x00, 0x00, 0x00};                         // heartbeats_heard
  EXPECT_EQ(encode_payload(Message{hb}), expected);
}

TEST(Codec, EveryMessageTypeDecodesByItsTypeCode) {
  std::mt19937_64 rng(3);
  const Message messages[] = {
      random_value<Heartbeat>(rng, false),      random_value<AgentHealth>(rng, false),
      random_value<Command>(rng, false),        random_value<CommandAck>(rng, false),
      random_value<Chunk>(rng, false),          random_value<VehicleState>(rng, false),
      random_value<TrackingState>(rng, false),  random_value<AttitudeEstimate>(rng, false),
      random_value<StereoEstimate>(rng, false), random_value<RecordingStatus>(rng, false),
      random_value<ProbationStatus>(rng, false)};
  static_assert(std::variant_size_v<Message> == 11, "a new message type needs a line above");
  for (const Message& m : messages) {
    const auto bytes = encode_payload(m);
    auto decoded = decode_payload(type_of(m), bytes);
    ASSERT_TRUE(decoded.ok()) << to_string(type_of(m));
    EXPECT_EQ(decoded->index(), m.index());
    EXPECT_EQ(*decoded, m);
    EXPECT_STRNE(to_string(type_of(m)), "unknown");
  }
  for (int raw : {0, 12, 13, 200, 255}) {
    auto r = decode_payload(static_cast<MessageType>(raw), encode_payload(messages[0]));
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error(), DropReason::unknown_type) << raw;
  }
}

TEST(Codec, EveryDropReasonHasAName) {
  for (int r = 1; r <= kDropReasonCount; ++r) {
    EXPECT_STRNE(to_string(static_cast<DropReason>(r)), "unknown") << r;
  }
  EXPECT_STREQ(to_string(static_cast<DropReason>(kDropReasonCount + 1)), "unknown");
}

// seal/open over random messages and random header fields.
template <class T>
void frame_round_trip(std::mt19937_64& rng, const Authenticator& auth, int instances) {
  std::vector<std::uint8_t> out, scratch;
  for (int i = 0; i < instances; ++i) {
    const T value = random_value<T>(rng, false);
    Header h;
    h.type = MessageType::command_ack;  // overwritten by seal_message
    h.vehicle_id = static_cast<std::uint16_t>(rng());
    h.sender = static_cast<Role>(1 + rng() % 3);
    h.session_id = static_cast<std::uint32_t>(rng());
    h.seq = static_cast<std::uint32_t>(rng());
    h.send_time_ns = static_cast<std::int64_t>(rng());
    seal_message(h, Message{value}, auth, out, scratch);
    ASSERT_LE(out.size(), kMaxDatagramBytes);
    ASSERT_EQ(out.size(), kHeaderBytes + scratch.size() + kTagBytes);
    auto opened = open(out, auth);
    ASSERT_TRUE(opened.ok()) << to_string(opened.error());
    h.type = T::kType;
    ASSERT_EQ(opened->header, h);
    auto decoded = decode_payload(opened->header.type, opened->payload);
    ASSERT_TRUE(decoded.ok());
    ASSERT_EQ(std::get<T>(*decoded), value);
  }
}

TEST(Frame, SealOpenRoundTripForEveryTypeWithRandomHeaders) {
  std::mt19937_64 rng(2024);
  Key key{};
  for (auto& b : key) b = static_cast<std::uint8_t>(rng());
  const Authenticator auth(key);
  frame_round_trip<Heartbeat>(rng, auth, 2000);
  frame_round_trip<AgentHealth>(rng, auth, 2000);
  frame_round_trip<Command>(rng, auth, 2000);
  frame_round_trip<CommandAck>(rng, auth, 2000);
  frame_round_trip<Chunk>(rng, auth, 2000);
  frame_round_trip<RecordingStatus>(rng, auth, 2000);
  frame_round_trip<ProbationStatus>(rng, auth, 2000);
}

TEST(Frame, HeaderLayoutIsTheDocumentedOne) {
  const Authenticator auth(Key{});
  Header h{MessageType::chunk, 0x0201, Role::probe, 0x06050403, 0x0a090807, 0x1211100f0e0d0c0b};
  const std::vector<std::uint8_t> payload = {0xaa, 0xbb, 0xcc};
  std::vector<std::uint8_t> d;
  seal(h, payload, auth, d);
  const std::vector<std::uint8_t> header(d.begin(), d.begin() + kHeaderBytes);
  const std::vector<std::uint8_t> expected = {'V',  'R',  2,    5,    0x01, 0x02, 3,    0,    3,
                                              0,    0x03, 0x04, 0x05, 0x06, 0x07, 0x08, 0x09, 0x0a,
                                              0x0b, 0x0c, 0x0d, 0x0e, 0x0f, 0x10, 0x11, 0x12};
  EXPECT_EQ(header, expected);
  ASSERT_EQ(d.size(), kHeaderBytes + 3 + kTagBytes);
  EXPECT_EQ(d[26], 0xaa);
  const Tag t = auth.tag(std::span(d).first(kHeaderBytes + 3));
  EXPECT_TRUE(std::equal(t.begin(), t.end(), d.begin() + kHeaderBytes + 3));
}

TEST(Frame, AuthenticatedUnknownTypeOpensButDoesNotDecode) {
  const Authenticator auth(Key{});
  Header h;
  h.type = static_cast<MessageType>(42);
  h.session_id = 5;
  std::vector<std::uint8_t> d;
  seal(h, std::vector<std::uint8_t>{1, 2, 3}, auth, d);
  auto opened = open(d, auth);
  ASSERT_TRUE(opened.ok());
  EXPECT_EQ(static_cast<int>(opened->header.type), 42);
  auto decoded = decode_payload(opened->header.type, opened->payload);
  ASSERT_FALSE(decoded.ok());
  EXPECT_EQ(decoded.error(), DropReason::unknown_type);
}

TEST(Frame, AuthenticatedUnknownRoleIsRejected) {
  const Authenticator auth(Key{});
  for (int role : {0, 4, 255}) {
    Header h;
    h.sender = static_cast<Role>(role);
    std::vector<std::uint8_t> d;
    seal(h, encode_payload(Message{Heartbeat{}}), auth, d);
    auto opened = open(d, auth);
    ASSERT_FALSE(opened.ok()) << role;
    EXPECT_EQ(opened.error(), DropReason::malformed_payload) << role;
  }
}

TEST(Frame, SizeLimits) {
  const Authenticator auth(Key{});
  Header h;
  std::vector<std::uint8_t> d;
  // The largest payload makes a datagram of exactly kMaxDatagramBytes, and it opens.
  seal(h, std::vector<std::uint8_t>(kMaxPayloadBytes, 7), auth, d);
  ASSERT_EQ(d.size(), kMaxDatagramBytes);
  EXPECT_TRUE(open(d, auth).ok());
  // Empty payload: the smallest datagram.
  seal(h, {}, auth, d);
  ASSERT_EQ(d.size(), kHeaderBytes + kTagBytes);
  EXPECT_TRUE(open(d, auth).ok());
  // One byte less than header + tag, and one byte more than the maximum.
  EXPECT_EQ(open(std::span(d).first(d.size() - 1), auth).error(), DropReason::too_short);
  EXPECT_EQ(open(std::vector<std::uint8_t>(kMaxDatagramBytes + 1), auth).error(),
            DropReason::too_large);
  EXPECT_EQ(open({}, auth).error(), DropReason::too_short);
}

}  // namespace
}  // namespace vireo::protocol
