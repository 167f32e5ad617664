#include "agent/ground_station.h"

#include <boost/asio/executor_work_guard.hpp>

#include <condition_variable>

namespace vireo::testing {

using namespace vireo::protocol;

// Passes everything through to a UDP transport and keeps a copy of what goes out.
class GroundStation::Tap final : public transport::Transport {
 public:
  Tap(std::unique_ptr<transport::Transport> inner, GroundStation& owner)
      : inner_(std::move(inner)), owner_(owner) {}
  void start(transport::ReceiveHandler handler) override { inner_->start(std::move(handler)); }
  void send(std::span<const std::uint8_t> datagram, const transport::Endpoint& to) override {
    {
      std::lock_guard lock(owner_.mutex_);
      if (owner_.sent_.size() < 4096) owner_.sent_.emplace_back(datagram.begin(), datagram.end());
    }
    inner_->send(datagram, to);
  }
  void send_raw(std::span<const std::uint8_t> datagram, const transport::Endpoint& to) {
    inner_->send(datagram, to);
  }
  transport::Endpoint local_endpoint() const override { return inner_->local_endpoint(); }
  void close() override { inner_->close(); }
  transport::TransportStats stats() const override { return inner_->stats(); }

 private:
  std::unique_ptr<transport::Transport> inner_;
  GroundStation& owner_;
};

GroundStation::GroundStation(const link::Endpoint& agent, const Key& key) {
  std::promise<void> ready;
  thread_ = std::thread([&] {
    // The link is made, used and destroyed on this thread (link.h's rule).
    auto guard = boost::asio::make_work_guard(io_);
    link::LinkConfig config;
    config.role = Role::ground_station;
    config.key = key;
    config.fixed_peers = {agent};
    auto tap = std::make_unique<Tap>(
        transport::make_udp(io_, link::Endpoint(boost::asio::ip::make_address("127.0.0.1"), 0)),
        *this);
    tap_ = tap.get();
    link_ = std::make_unique<link::Link>(io_, std::move(tap), config);
    link_->on_message = [this](const link::Inbound& in) {
      if (const auto* h = std::get_if<AgentHealth>(&in.message)) {
        std::lock_guard lock(mutex_);
        health_.push_back({link::steady_now_ns(), *h});
        changed_.notify_all();
      } else if (const auto* v = std::get_if<VehicleState>(&in.message)) {
        std::lock_guard lock(mutex_);
        states_.push_back(*v);
      } else if (const auto* t = std::get_if<TrackingState>(&in.message)) {
        std::lock_guard lock(mutex_);
        tracking_.push_back(*t);
        changed_.notify_all();
      } else if (const auto* p = std::get_if<ProbationStatus>(&in.message)) {
        std::lock_guard lock(mutex_);
        probation_.push_back(*p);
        changed_.notify_all();
      }
    };
    link_->on_transfer = [this](const link::Endpoint&, Transfer t) {
      std::lock_guard lock(mutex_);
      if (t.content == ContentKind::thumbnail_jpeg) thumbnails_.push_back(std::move(t.data));
      if (t.content == ContentKind::controller_file) controller_files_.push_back(std::move(t.data));
      changed_.notify_all();
    };
    link_->on_command_outcome = [this](const CommandOutcome& o) {
      std::lock_guard lock(mutex_);
      outcomes_.push_back(o);
      changed_.notify_all();
    };
    link_->start();
    ready.set_value();
    io_.run();
  });
  ready.get_future().wait();
}

GroundStation::~GroundStation() {
  boost::asio::post(io_, [this] {
    link_.reset();
    io_.stop();
  });
  thread_.join();
}

std::optional<link::PeerStatus> GroundStation::agent() {
  auto peers = call([](link::Link& l) { return l.peers(); });
  if (peers.empty()) return std::nullopt;
  return peers.front();
}

bool GroundStation::wait_connected(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    const auto a = agent();
    if (a && a->alive && a->confirmed) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

std::optional<CommandOutcome> GroundStation::command(CommandKind kind,
                                                     std::vector<std::uint8_t> body,
                                                     std::chrono::milliseconds timeout) {
  const auto id = call([&](link::Link& l) { return l.send_command(kind, std::move(body)); });
  if (!id) return std::nullopt;
  std::unique_lock lock(mutex_);
  std::optional<CommandOutcome> found;
  changed_.wait_for(lock, timeout, [&] {
    for (const CommandOutcome& o : outcomes_) {
      if (o.command_id == *id) {
        found = o;
        return true;
      }
    }
    return false;
  });
  return found;
}

std::vector<HealthSample> GroundStation::health() const {
  std::lock_guard lock(mutex_);
  return health_;
}

std::size_t GroundStation::health_between(std::int64_t from_ns, std::int64_t to_ns) const {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const HealthSample& s : health_) n += s.arrived_ns >= from_ns && s.arrived_ns < to_ns;
  return n;
}

std::optional<AgentHealth> GroundStation::last_health() const {
  std::lock_guard lock(mutex_);
  if (health_.empty()) return std::nullopt;
  return health_.back().health;
}

std::vector<VehicleState> GroundStation::vehicle_states() const {
  std::lock_guard lock(mutex_);
  return states_;
}

std::vector<TrackingState> GroundStation::tracking_states() const {
  std::lock_guard lock(mutex_);
  return tracking_;
}

std::vector<std::vector<std::uint8_t>> GroundStation::thumbnails(std::size_t from) const {
  std::lock_guard lock(mutex_);
  if (from >= thumbnails_.size()) return {};
  return {thumbnails_.begin() + static_cast<std::ptrdiff_t>(from), thumbnails_.end()};
}

std::vector<ProbationStatus> GroundStation::probation_statuses() const {
  std::lock_guard lock(mutex_);
  return probation_;
}

std::vector<std::vector<std::uint8_t>> GroundStation::controller_files() const {
  std::lock_guard lock(mutex_);
  return controller_files_;
}

std::vector<CommandOutcome> GroundStation::outcomes() const {
  std::lock_guard lock(mutex_);
  return outcomes_;
}

std::uint32_t GroundStation::send_transfer(ContentKind content, std::vector<std::uint8_t> data) {
  return call([&](link::Link& l) { return l.broadcast_transfer(content, data); });
}

std::vector<std::vector<std::uint8_t>> GroundStation::sent() const {
  std::lock_guard lock(mutex_);
  return sent_;
}

void GroundStation::inject(std::vector<std::vector<std::uint8_t>> datagrams) {
  call([&](link::Link& l) {
    const auto peers = l.peers();
    if (peers.empty()) return 0;
    for (const auto& d : datagrams) tap_->send_raw(d, peers.front().endpoint);
    return 0;
  });
}

void GroundStation::stop() {
  call([](link::Link& l) {
    l.stop();
    return 0;
  });
}

std::uint64_t GroundStation::sent_count() {
  return call([](link::Link& l) { return l.transport_stats().sent; });
}

link::Endpoint GroundStation::local_endpoint() {
  return call([](link::Link& l) { return l.local_endpoint(); });
}

}  // namespace vireo::testing
