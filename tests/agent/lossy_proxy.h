/// @file
/// A lossy UDP proxy for tests: the ground station talks to the proxy's port, the proxy to the
/// agent, and every datagram either way may be dropped, duplicated or held back behind later
/// ones. The faults hit the real agent's link without changing the product; each direction has
/// its own seeded RNG, so the fault decisions are reproducible for the same datagram order.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

#include <netinet/in.h>

namespace vireo::testing {

struct ProxyFaults {
  double loss = 0;       ///< probability a datagram is dropped
  double duplicate = 0;  ///< probability a datagram is sent twice
  double reorder = 0;    ///< probability it is held back until a later one has gone (or max_hold)
  /// A held datagram goes out after the next one, or after this long if nothing follows (the
  /// ground station's side is quiet between heartbeats; it must not be held for good).
  std::chrono::milliseconds max_hold{300};
  std::uint64_t seed = 1;
};

struct ProxyDirectionStats {
  std::uint64_t received = 0;    ///< datagrams that reached the proxy
  std::uint64_t dropped = 0;     ///< lost on purpose
  std::uint64_t duplicated = 0;  ///< sent twice
  std::uint64_t held = 0;        ///< held back
  std::uint64_t overtaken = 0;   ///< held ones that went out after a later datagram (reordered)
  std::uint64_t sent = 0;        ///< datagrams sent on, copies included
};

/// Thread-safe: the proxy runs on its own thread; stats may be read from any.
class LossyProxy {
 public:
  /// Forwards to 127.0.0.1:`agent_port`; the ground station is whoever sends to port() first.
  LossyProxy(std::uint16_t agent_port, ProxyFaults faults);
  ~LossyProxy();
  LossyProxy(const LossyProxy&) = delete;
  LossyProxy& operator=(const LossyProxy&) = delete;

  /// Faults on (the default) or off: off, datagrams pass straight through, uncounted (set-up).
  void set_faulty(bool on);
  /// The loopback port the ground station sends to.
  std::uint16_t port() const { return front_port_; }
  ProxyDirectionStats to_agent() const;
  ProxyDirectionStats to_ground() const;

 private:
  struct Held {
    std::vector<std::uint8_t> bytes;
    int copies;
    std::chrono::steady_clock::time_point release_at;
  };
  struct Direction {
    int out_fd = -1;
    sockaddr_in to{};
    bool to_known = false;
    std::mt19937_64 rng;
    std::deque<Held> held;
    ProxyDirectionStats stats;
  };
  void run();
  void forward(Direction& d, const std::uint8_t* data, std::size_t n);
  void release_due(Direction& d, std::chrono::steady_clock::time_point now);
  void send(Direction& d, const std::vector<std::uint8_t>& bytes, int copies);
  bool chance(Direction& d, double p);

  ProxyFaults faults_;
  int front_fd_ = -1;  ///< the ground station's side
  int back_fd_ = -1;   ///< the agent's side
  std::uint16_t front_port_ = 0;
  sockaddr_in agent_{};
  mutable std::mutex mutex_;  ///< guards the directions' stats (and GS address)
  Direction up_;              ///< ground station -> agent
  Direction down_;            ///< agent -> ground station
  bool faulty_ = true;        ///< guarded by mutex_
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace vireo::testing
