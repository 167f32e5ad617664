/// @file
/// Datagram transports behind one interface: UDP (Boost.Asio), an in-process pair, and a
/// fault-injecting wrapper. Thread-safety: every call, and every receive handler, runs on the
/// io_context the transport was made with; post to it from other threads.
#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>

#include "base/result.h"

namespace vireo::transport {

using Endpoint = boost::asio::ip::udp::endpoint;
using ReceiveHandler =
    std::function<void(std::span<const std::uint8_t> datagram, const Endpoint& from)>;

struct TransportStats {
  std::uint64_t sent = 0;
  std::uint64_t send_failed = 0;  ///< socket full or unreachable: dropped, never blocks
  std::uint64_t received = 0;
  std::uint64_t oversized = 0;  ///< longer than the receive buffer: dropped
};

class Transport {
 public:
  virtual ~Transport() = default;
  /// Starts delivering received datagrams to `handler`.
  virtual void start(ReceiveHandler handler) = 0;
  /// Sends a copy of `datagram`; never blocks (a datagram that cannot go now is dropped and
  /// counted).
  virtual void send(std::span<const std::uint8_t> datagram, const Endpoint& to) = 0;
  virtual Endpoint local_endpoint() const = 0;
  virtual void close() = 0;
  virtual TransportStats stats() const = 0;
};

/// Parses "HOST:PORT" (HOST a name or IPv4/IPv6 literal, "[::1]:PORT" for IPv6). Resolves names.
base::Result<Endpoint, std::string> parse_endpoint(const std::string& text);

/// UDP socket bound to `local` (port 0 = any free port).
std::unique_ptr<Transport> make_udp(boost::asio::io_context& io, const Endpoint& local);

/// Two transports wired to each other inside one process. `a` appears to `b` as `a_address`
/// and vice versa.
struct InProcessPair {
  std::unique_ptr<Transport> a;
  std::unique_ptr<Transport> b;
};
InProcessPair make_in_process_pair(boost::asio::io_context& io);

struct Faults {
  double loss = 0;       ///< probability a datagram is dropped
  double duplicate = 0;  ///< probability it is sent twice
  double reorder = 0;    ///< probability it is held back behind the next one
  double corrupt = 0;    ///< probability one random byte is flipped
  double delay_ms = 0;   ///< added latency
  double jitter_ms = 0;  ///< uniform extra latency 0..jitter
  std::uint64_t seed = 1;
};

struct FaultStats {
  std::uint64_t dropped = 0;
  std::uint64_t duplicated = 0;
  std::uint64_t reordered = 0;
  std::uint64_t corrupted = 0;
};

/// Wraps a transport and applies `faults` to what it sends.
std::unique_ptr<Transport> make_fault_injector(boost::asio::io_context& io,
                                               std::unique_ptr<Transport> inner, Faults faults,
                                               FaultStats* stats_out = nullptr);

}  // namespace vireo::transport
