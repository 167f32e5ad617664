/// @file
/// A ground station for tests: a vireo::link::Link (role ground_station, the agent as its fixed
/// peer) on its own io_context thread, over real UDP on loopback. It records every AgentHealth
/// with its arrival time and keeps a copy of every datagram it sends, so a test can replay them.
#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "link/link.h"

namespace vireo::testing {

struct HealthSample {
  std::int64_t arrived_ns;  ///< steady clock
  protocol::AgentHealth health;
};

/// Thread-safe: every public member may be called from the test thread.
class GroundStation {
 public:
  GroundStation(const link::Endpoint& agent, const protocol::Key& key);
  ~GroundStation();
  GroundStation(const GroundStation&) = delete;
  GroundStation& operator=(const GroundStation&) = delete;

  /// Runs `f(link)` on the link's thread and returns its result.
  template <class F>
  auto call(F f) -> decltype(f(std::declval<link::Link&>())) {
    using R = decltype(f(std::declval<link::Link&>()));
    std::packaged_task<R()> task([&] { return f(*link_); });
    auto result = task.get_future();
    boost::asio::post(io_, [&task] { task(); });
    return result.get();
  }

  /// The agent as this end sees it (nullopt before the link exists).
  std::optional<link::PeerStatus> agent();
  /// Waits until the agent is alive and confirmed (it hears us too).
  bool wait_connected(std::chrono::milliseconds timeout);
  /// Sends a command and waits for its outcome (applied, rejected, or timed out).
  std::optional<protocol::CommandOutcome> command(protocol::CommandKind kind,
                                                  std::vector<std::uint8_t> body,
                                                  std::chrono::milliseconds timeout);

  std::vector<HealthSample> health() const;
  /// AgentHealth messages that arrived in [from_ns, to_ns) (steady clock).
  std::size_t health_between(std::int64_t from_ns, std::int64_t to_ns) const;
  /// The last AgentHealth that arrived, if any.
  std::optional<protocol::AgentHealth> last_health() const;
  /// Waits for an AgentHealth that arrived after `after_ns` and satisfies `pred`.
  template <class P>
  std::optional<protocol::AgentHealth> wait_health(std::int64_t after_ns, P pred,
                                                   std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::unique_lock lock(mutex_);
    while (true) {
      for (const HealthSample& s : health_) {
        if (s.arrived_ns > after_ns && pred(s.health)) return s.health;
      }
      if (changed_.wait_until(lock, deadline) == std::cv_status::timeout) return std::nullopt;
    }
  }

  /// Waits for a TrackingState (any received so far counts) that satisfies `pred`; the first.
  template <class P>
  std::optional<protocol::TrackingState> wait_tracking_state(
      P pred, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::unique_lock lock(mutex_);
    while (true) {
      for (const protocol::TrackingState& s : tracking_) {
        if (pred(s)) return s;
      }
      if (changed_.wait_until(lock, deadline) == std::cv_status::timeout) return std::nullopt;
    }
  }

  /// Every VehicleState received, in arrival order.
  std::vector<protocol::VehicleState> vehicle_states() const;
  /// Every TrackingState received, in arrival order.
  std::vector<protocol::TrackingState> tracking_states() const;
  /// Every completed thumbnail_jpeg transfer's bytes, in arrival order, from the `from`th on.
  std::vector<std::vector<std::uint8_t>> thumbnails(std::size_t from = 0) const;
  /// Every ProbationStatus received, in arrival order.
  std::vector<protocol::ProbationStatus> probation_statuses() const;
  /// Waits for a ProbationStatus (any received so far counts) that satisfies `pred`; the first.
  template <class P>
  std::optional<protocol::ProbationStatus> wait_probation(P pred,
                                                          std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::unique_lock lock(mutex_);
    while (true) {
      for (const protocol::ProbationStatus& s : probation_) {
        if (pred(s)) return s;
      }
      if (changed_.wait_until(lock, deadline) == std::cv_status::timeout) return std::nullopt;
    }
  }
  /// Every completed controller_file transfer's bytes, in arrival order.
  std::vector<std::vector<std::uint8_t>> controller_files() const;
  /// Every command outcome the link reported, in order.
  std::vector<protocol::CommandOutcome> outcomes() const;
  /// Sends a chunked transfer to the agent; returns its transfer id.
  std::uint32_t send_transfer(protocol::ContentKind content, std::vector<std::uint8_t> data);

  /// Stops the link (its socket closes); the object stays usable for queries.
  void stop();
  /// Datagrams this end's socket sent, the link's and inject()'s.
  std::uint64_t sent_count();

  /// Copies of the datagrams this end sent so far (the first 4096).
  std::vector<std::vector<std::uint8_t>> sent() const;
  /// Sends raw datagrams from this end's own socket, bypassing the link (replays, garbage).
  void inject(std::vector<std::vector<std::uint8_t>> datagrams);
  link::Endpoint local_endpoint();

 private:
  class Tap;
  boost::asio::io_context io_;
  std::unique_ptr<link::Link> link_;
  Tap* tap_ = nullptr;  ///< owned by link_
  std::thread thread_;

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::vector<HealthSample> health_;
  std::vector<protocol::VehicleState> states_;
  std::vector<protocol::TrackingState> tracking_;
  std::vector<std::vector<std::uint8_t>> thumbnails_;
  std::vector<std::vector<std::uint8_t>> sent_;
  std::vector<protocol::CommandOutcome> outcomes_;
  std::vector<protocol::ProbationStatus> probation_;
  std::vector<std::vector<std::uint8_t>> controller_files_;
};

}  // namespace vireo::testing
