// UDP, the in-process pair, endpoint parsing and the fault injector.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>

#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>

#include "transport/transport.h"

namespace vireo::transport {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

struct Received {
  std::vector<std::uint8_t> bytes;
  Endpoint from;
};

// Runs the io_context until `done()` or the deadline; true when done.
template <class Pred>
bool run_until(boost::asio::io_context& io, Pred done, std::chrono::milliseconds deadline = 3s) {
  const auto end = std::chrono::steady_clock::now() + deadline;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    io.restart();
    io.run_for(2ms);
  }
  return true;
}

Endpoint loopback(unsigned short port = 0) {
  return {boost::asio::ip::address_v4::loopback(), port};
}

std::vector<std::uint8_t> numbered(std::uint32_t n, std::size_t size = 64) {
  std::vector<std::uint8_t> d(size, static_cast<std::uint8_t>(n * 7));
  std::memcpy(d.data(), &n, sizeof n);
  return d;
}
std::uint32_t number_of(const std::vector<std::uint8_t>& d) {
  std::uint32_t n = 0;
  std::memcpy(&n, d.data(), sizeof n);
  return n;
}

// ---- parse_endpoint ---------------------------------------------------------------------------

TEST(ParseEndpoint, AcceptsAddressesAndNames) {
  auto v4 = parse_endpoint("127.0.0.1:5");
  ASSERT_TRUE(v4.ok()) << v4.error();
  EXPECT_EQ(v4->address(), boost::asio::ip::make_address("127.0.0.1"));
  EXPECT_EQ(v4->port(), 5);
  auto v6 = parse_endpoint("[::1]:5");
  ASSERT_TRUE(v6.ok()) << v6.error();
  EXPECT_TRUE(v6->address().is_v6());
  EXPECT_EQ(v6->address(), boost::asio::ip::make_address("::1"));
  EXPECT_EQ(v6->port(), 5);
  auto name = parse_endpoint("localhost:5");
  ASSERT_TRUE(name.ok()) << name.error();
  EXPECT_TRUE(name->address().is_loopback());
  EXPECT_EQ(name->port(), 5);
  auto high = parse_endpoint("10.1.2.3:65535");
  ASSERT_TRUE(high.ok());
  EXPECT_EQ(high->port(), 65535);
}

TEST(ParseEndpoint, RejectsMalformedTextAndNamesIt) {
  for (const std::string text : {"nohost", ":5", "1.2.3.4:99999", "h:abc", "1.2.3.4:", "1.2.3.4:-1",
                                 "1.2.3.4:5x", "", "[::1]", "1.2.3.4:65536"}) {
    auto r = parse_endpoint(text);
    ASSERT_FALSE(r.ok()) << "'" << text << "' was accepted";
    EXPECT_THAT(r.error(), HasSubstr("'" + text + "'"));
  }
  EXPECT_THAT(parse_endpoint("1.2.3.4:99999").error(), HasSubstr("port '99999'"));
  EXPECT_THAT(parse_endpoint("h:abc").error(), HasSubstr("port 'abc'"));
  EXPECT_THAT(parse_endpoint("nohost").error(), HasSubstr("HOST:PORT"));
}

// ---- UDP --------------------------------------------------------------------------------------

TEST(UdpTransport, SendsAndReceivesOnLoopback) {
  boost::asio::io_context io;
  auto a = make_udp(io, loopback());
  auto b = make_udp(io, loopback());
  ASSERT_NE(a->local_endpoint().port(), 0);
  ASSERT_NE(a->local_endpoint().port(), b->local_endpoint().port());
  std::vector<Received> at_a, at_b;
  a->start([&](std::span<const std::uint8_t> d, const Endpoint& from) {
    at_a.push_back({{d.begin(), d.end()}, from});
  });
  b->start([&](std::span<const std::uint8_t> d, const Endpoint& from) {
    at_b.push_back({{d.begin(), d.end()}, from});
  });
  for (std::uint32_t i = 0; i < 50; ++i) a->send(numbered(i), b->local_endpoint());
  b->send(numbered(1000, 1400), a->local_endpoint());
  ASSERT_TRUE(run_until(io, [&] { return at_b.size() == 50 && at_a.size() == 1; }));
  for (std::uint32_t i = 0; i < 50; ++i) {
    EXPECT_EQ(at_b[i].bytes, numbered(i));  // loopback keeps order
    EXPECT_EQ(at_b[i].from, a->local_endpoint());
  }
  EXPECT_EQ(at_a[0].bytes, numbered(1000, 1400));
  EXPECT_EQ(a->stats().sent, 50u);
  EXPECT_EQ(b->stats().received, 50u);
  EXPECT_EQ(a->stats().received, 1u);
  EXPECT_EQ(a->stats().send_failed, 0u);
}

TEST(UdpTransport, OversizedDatagramIsCountedAndNotDelivered) {
  boost::asio::io_context io;
  auto a = make_udp(io, loopback());
  auto b = make_udp(io, loopback());
  std::vector<std::size_t> sizes;
  b->start([&](std::span<const std::uint8_t> d, const Endpoint&) { sizes.push_back(d.size()); });
  a->send(std::vector<std::uint8_t>(2048, 1), b->local_endpoint());
  a->send(std::vector<std::uint8_t>(9000, 2), b->local_endpoint());
  a->send(std::vector<std::uint8_t>(2047, 3), b->local_endpoint());
  a->send(std::vector<std::uint8_t>(0), b->local_endpoint());
  a->send(std::vector<std::uint8_t>(10, 4), b->local_endpoint());
  ASSERT_TRUE(run_until(io, [&] { return b->stats().received == 5; }));
  EXPECT_EQ(b->stats().oversized, 2u);
  EXPECT_EQ(sizes, (std::vector<std::size_t>{2047, 0, 10}));
}

TEST(UdpTransport, KeepsReceivingAfterSendingToAClosedPort) {
  boost::asio::io_context io;
  auto a = make_udp(io, loopback());
  auto b = make_udp(io, loopback());
  Endpoint closed;
  {
    auto gone = make_udp(io, loopback());
    closed = gone->local_endpoint();
  }
  int at_a = 0;
  a->start([&](std::span<const std::uint8_t>, const Endpoint&) { ++at_a; });
  b->start([](std::span<const std::uint8_t>, const Endpoint&) {});
  // The ICMP port-unreachable for these comes back to a's socket as an error on receive.
  for (int i = 0; i < 5; ++i) a->send(numbered(i), closed);
  io.restart();
  io.run_for(20ms);
  for (int i = 0; i < 5; ++i) b->send(numbered(i), a->local_endpoint());
  ASSERT_TRUE(run_until(io, [&] { return at_a == 5; }));
}

TEST(UdpTransport, BindingAPortInUseFails) {
  boost::asio::io_context io;
  auto a = make_udp(io, loopback());
  EXPECT_THROW(make_udp(io, a->local_endpoint()), boost::system::system_error);
}

TEST(UdpTransport, CloseStopsDeliveryAndSending) {
  boost::asio::io_context io;
  auto a = make_udp(io, loopback());
  auto b = make_udp(io, loopback());
  int at_b = 0;
  b->start([&](std::span<const std::uint8_t>, const Endpoint&) { ++at_b; });
  const Endpoint to = b->local_endpoint();
  b->close();
  a->send(numbered(1), to);
  io.restart();
  io.run_for(20ms);
  EXPECT_EQ(at_b, 0);
  a->close();
  a->send(numbered(2), to);
  EXPECT_EQ(a->stats().sent, 1u);
}

TEST(UdpTransport, WorksOverIpv6LoopbackWhenAvailable) {
  boost::asio::io_context io;
  std::unique_ptr<Transport> a, b;
  try {
    a = make_udp(io, {boost::asio::ip::address_v6::loopback(), 0});
    b = make_udp(io, {boost::asio::ip::address_v6::loopback(), 0});
  } catch (const boost::system::system_error& e) {
    GTEST_SKIP() << "no IPv6 loopback: " << e.what();
  }
  std::vector<Received> got;
  b->start([&](std::span<const std::uint8_t> d, const Endpoint& from) {
    got.push_back({{d.begin(), d.end()}, from});
  });
  a->send(numbered(6), b->local_endpoint());
  ASSERT_TRUE(run_until(io, [&] { return got.size() == 1; }));
  EXPECT_EQ(got[0].bytes, numbered(6));
  EXPECT_EQ(got[0].from, a->local_endpoint());
}

// ---- in-process pair --------------------------------------------------------------------------

TEST(InProcessPair, DeliversBothWaysThroughTheIoContext) {
  boost::asio::io_context io;
  auto [a, b] = make_in_process_pair(io);
  std::vector<Received> at_a, at_b;
  a->start([&](std::span<const std::uint8_t> d, const Endpoint& from) {
    at_a.push_back({{d.begin(), d.end()}, from});
  });
  b->start([&](std::span<const std::uint8_t> d, const Endpoint& from) {
    at_b.push_back({{d.begin(), d.end()}, from});
  });
  EXPECT_NE(a->local_endpoint(), b->local_endpoint());
  for (std::uint32_t i = 0; i < 10; ++i) a->send(numbered(i), b->local_endpoint());
  b->send(numbered(99), a->local_endpoint());
  EXPECT_TRUE(at_b.empty()) << "delivered from inside send()";
  io.poll();
  ASSERT_EQ(at_b.size(), 10u);
  ASSERT_EQ(at_a.size(), 1u);
  for (std::uint32_t i = 0; i < 10; ++i) {
    EXPECT_EQ(at_b[i].bytes, numbered(i));
    EXPECT_EQ(at_b[i].from, a->local_endpoint());
  }
  EXPECT_EQ(at_a[0].from, b->local_endpoint());
  EXPECT_EQ(a->stats().sent, 10u);
  EXPECT_EQ(b->stats().received, 10u);
}

TEST(InProcessPair, ClosedOrDestroyedEndDropsSafely) {
  boost::asio::io_context io;
  auto pair = make_in_process_pair(io);
  int at_b = 0;
  pair.b->start([&](std::span<const std::uint8_t>, const Endpoint&) { ++at_b; });
  pair.a->send(numbered(1), {});
  pair.b->close();
  pair.a->send(numbered(2), {});
  io.restart();
  io.poll();
  EXPECT_EQ(at_b, 0);
  pair.a->send(numbered(3), {});
  pair.b.reset();  // destroyed with a datagram on its way
  io.restart();
  io.poll();
  pair.a->close();
  pair.a->send(numbered(4), {});
  EXPECT_EQ(pair.a->stats().sent, 3u);
}

// ---- fault injector ---------------------------------------------------------------------------

struct FaultRig {
  boost::asio::io_context io;
  FaultStats fstats;
  std::unique_ptr<Transport> tx;
  std::unique_ptr<Transport> rx;
  std::vector<std::vector<std::uint8_t>> got;

  explicit FaultRig(Faults f) {
    auto pair = make_in_process_pair(io);
    tx = make_fault_injector(io, std::move(pair.a), f, &fstats);
    rx = std::move(pair.b);
    rx->start([this](std::span<const std::uint8_t> d, const Endpoint&) {
      got.emplace_back(d.begin(), d.end());
    });
    tx->start([](std::span<const std::uint8_t>, const Endpoint&) {});
  }
  void send_numbered(std::uint32_t n) {
    for (std::uint32_t i = 0; i < n; ++i) tx->send(numbered(i), rx->local_endpoint());
    io.restart();
    io.poll();
  }
};

// |x - n p| <= 5 standard deviations of a binomial(n, p).
void expect_binomial(std::uint64_t x, std::uint64_t n, double p) {
  const double sd = std::sqrt(static_cast<double>(n) * p * (1 - p));
  EXPECT_NEAR(static_cast<double>(x), static_cast<double>(n) * p, 5 * sd) << x << " of " << n;
}

TEST(FaultInjector, LossDropsTheConfiguredFraction) {
  FaultRig rig({.loss = 0.2, .seed = 11});
  rig.send_numbered(20000);
  expect_binomial(rig.fstats.dropped, 20000, 0.2);
  EXPECT_EQ(rig.got.size() + rig.fstats.dropped, 20000u);
  // What arrives is intact and in order.
  for (std::size_t i = 1; i < rig.got.size(); ++i)
    ASSERT_LT(number_of(rig.got[i - 1]), number_of(rig.got[i]));
  EXPECT_EQ(rig.fstats.duplicated + rig.fstats.reordered + rig.fstats.corrupted, 0u);
}

TEST(FaultInjector, SameSeedSameFaults) {
  FaultRig a({.loss = 0.3, .duplicate = 0.1, .reorder = 0.1, .seed = 5});
  FaultRig b({.loss = 0.3, .duplicate = 0.1, .reorder = 0.1, .seed = 5});
  FaultRig c({.loss = 0.3, .duplicate = 0.1, .reorder = 0.1, .seed = 6});
  a.send_numbered(2000);
  b.send_numbered(2000);
  c.send_numbered(2000);
  EXPECT_EQ(a.got, b.got);
  EXPECT_NE(a.got, c.got);
}

TEST(FaultInjector, DuplicatesTheConfiguredFraction) {
  FaultRig rig({.duplicate = 0.1, .seed = 12});
  rig.send_numbered(20000);
  expect_binomial(rig.fstats.duplicated, 20000, 0.1);
  EXPECT_EQ(rig.got.size(), 20000u + rig.fstats.duplicated);
  std::map<std::uint32_t, int> copies;
  for (const auto& d : rig.got) ++copies[number_of(d)];
  int twice = 0;
  for (const auto& [n, k] : copies) {
    ASSERT_LE(k, 2);
    twice += k == 2;
  }
  EXPECT_EQ(static_cast<std::uint64_t>(twice), rig.fstats.duplicated);
}

TEST(FaultInjector, ReordersByHoldingOneBehindTheNext) {
  FaultRig rig({.reorder = 0.1, .seed = 13});
  rig.send_numbered(20000);
  // Only drawn when nothing is held already: r = 0.1 (1 - r).
  expect_binomial(rig.fstats.reordered, 20000, 0.1 / 1.1);
  int inversions = 0;
  for (std::size_t i = 1; i < rig.got.size(); ++i) {
    inversions += number_of(rig.got[i]) < number_of(rig.got[i - 1]);
  }
  // Every held datagram goes out right after the next one, except one still held at the end.
  const std::uint64_t still_held = 20000 - rig.got.size();
  ASSERT_LE(still_held, 1u);
  EXPECT_EQ(static_cast<std::uint64_t>(inversions) + still_held, rig.fstats.reordered);
}

TEST(FaultInjector, DuplicatedDatagramsThatAreHeldBackKeepTheirCopy) {
  FaultRig rig({.duplicate = 1.0, .reorder = 0.3, .seed = 14});
  rig.send_numbered(5000);
  EXPECT_EQ(rig.fstats.duplicated, 5000u);
  EXPECT_GT(rig.fstats.reordered, 500u);
  std::map<std::uint32_t, int> copies;
  for (const auto& d : rig.got) ++copies[number_of(d)];
  const std::size_t held_at_end = copies.size() == 5000 ? 0 : 1;
  EXPECT_EQ(rig.got.size(), 2 * (5000 - held_at_end)) << "the stats say every datagram was doubled";
}

TEST(FaultInjector, CorruptsOneBitOfTheConfiguredFraction) {
  FaultRig rig({.corrupt = 0.1, .seed = 15});
  rig.send_numbered(20000);
  expect_binomial(rig.fstats.corrupted, 20000, 0.1);
  ASSERT_EQ(rig.got.size(), 20000u);
  std::uint64_t damaged = 0;
  for (std::uint32_t i = 0; i < 20000; ++i) {
    const auto want = numbered(i);
    const auto& have = rig.got[i];
    ASSERT_EQ(have.size(), want.size());
    int bits = 0;
    for (std::size_t k = 0; k < want.size(); ++k)
      bits += std::popcount(static_cast<unsigned>(want[k] ^ have[k]));
    ASSERT_LE(bits, 1) << "datagram " << i;
    damaged += bits;
  }
  EXPECT_EQ(damaged, rig.fstats.corrupted);
}

TEST(FaultInjector, DelaysDelivery) {
  FaultRig rig({.delay_ms = 40, .jitter_ms = 10, .seed = 16});
  const auto start = std::chrono::steady_clock::now();
  for (std::uint32_t i = 0; i < 20; ++i) rig.tx->send(numbered(i), rig.rx->local_endpoint());
  rig.io.restart();
  rig.io.poll();
  EXPECT_TRUE(rig.got.empty()) << "delivered without the delay";
  ASSERT_TRUE(run_until(rig.io, [&] { return rig.got.size() == 20; }));
  // Timers never fire early, so this lower bound is safe on a loaded machine.
  EXPECT_GE(std::chrono::steady_clock::now() - start, 40ms);
}

TEST(FaultInjector, PendingDelayedDatagramsAreDroppedWhenItIsDestroyed) {
  FaultRig rig({.delay_ms = 5, .seed = 17});
  rig.tx->send(numbered(1), rig.rx->local_endpoint());
  rig.tx.reset();
  rig.io.restart();
  rig.io.run_for(30ms);
  EXPECT_TRUE(rig.got.empty());
}

TEST(FaultInjector, PassesReceiveAndStatsThrough) {
  FaultRig rig({.loss = 1.0, .seed = 18});
  std::vector<std::uint8_t> got_at_tx;
  rig.tx->start([&](std::span<const std::uint8_t> d, const Endpoint&) {
    got_at_tx.assign(d.begin(), d.end());
  });
  rig.rx->send(numbered(42), rig.tx->local_endpoint());  // faults apply to sending only
  rig.send_numbered(100);
  EXPECT_TRUE(rig.got.empty());
  EXPECT_EQ(got_at_tx, numbered(42));
  EXPECT_EQ(rig.tx->stats().received, 1u);
  EXPECT_EQ(rig.tx->stats().sent, 0u);
  EXPECT_EQ(rig.fstats.dropped, 100u);
}

}  // namespace
}  // namespace vireo::transport
