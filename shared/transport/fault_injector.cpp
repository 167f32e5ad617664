#include <boost/asio/steady_timer.hpp>

#include <chrono>
#include <optional>
#include <random>
#include <vector>

#include "transport/transport.h"

namespace vireo::transport {
namespace {

// Faults are applied on the way out, so wrapping either end of a link degrades that direction.
class FaultInjector final : public Transport {
 public:
  FaultInjector(boost::asio::io_context& io, std::unique_ptr<Transport> inner, Faults f,
                FaultStats* out)
      : io_(io), inner_(std::move(inner)), faults_(f), rng_(f.seed), stats_out_(out) {
    alive_ = std::make_shared<bool>(true);
  }
  ~FaultInjector() override { *alive_ = false; }

  void start(ReceiveHandler handler) override { inner_->start(std::move(handler)); }

  void send(std::span<const std::uint8_t> datagram, const Endpoint& to) override {
    Packet p{{datagram.begin(), datagram.end()}, to};
    if (chance(faults_.loss)) {
      ++stats_.dropped;
      publish();
      return;
    }
    if (chance(faults_.corrupt) && !p.bytes.empty()) {
      std::uniform_int_distribution<std::size_t> where(0, p.bytes.size() - 1);
      std::uniform_int_distribution<int> bit(0, 7);
      p.bytes[where(rng_)] ^= static_cast<std::uint8_t>(1u << bit(rng_));
      ++stats_.corrupted;
    }
    const int copies = chance(faults_.duplicate) ? 2 : 1;
    if (copies == 2) ++stats_.duplicated;
    if (!held_ && chance(faults_.reorder)) {
      held_ = std::move(p);  // goes out right after the next datagram, with all its copies
      held_copies_ = copies;
      ++stats_.reordered;
      publish();
      return;
    }
    for (int i = 0; i < copies; ++i) deliver(p);
    if (held_) {
      for (int i = 0; i < held_copies_; ++i) deliver(*held_);
      held_.reset();
    }
    publish();
  }

  Endpoint local_endpoint() const override { return inner_->local_endpoint(); }
  void close() override { inner_->close(); }
  TransportStats stats() const override { return inner_->stats(); }

 private:
  struct Packet {
    std::vector<std::uint8_t> bytes;
    Endpoint to;
  };

  bool chance(double p) { return p > 0 && std::uniform_real_distribution<double>(0, 1)(rng_) < p; }

  void deliver(const Packet& p) {
    double ms = faults_.delay_ms;
    if (faults_.jitter_ms > 0)
      ms += std::uniform_real_distribution<double>(0, faults_.jitter_ms)(rng_);
    if (ms <= 0) {
      inner_->send(p.bytes, p.to);
      return;
    }
    auto timer = std::make_shared<boost::asio::steady_timer>(
        io_, std::chrono::microseconds(static_cast<std::int64_t>(ms * 1000)));
    timer->async_wait([this, timer, p, alive = alive_](const boost::system::error_code& error) {
      if (!error && *alive) inner_->send(p.bytes, p.to);
    });
  }

  void publish() {
    if (stats_out_) *stats_out_ = stats_;
  }

  boost::asio::io_context& io_;
  std::unique_ptr<Transport> inner_;
  Faults faults_;
  std::mt19937_64 rng_;
  std::optional<Packet> held_;
  int held_copies_ = 0;
  FaultStats stats_;
  FaultStats* stats_out_;
  std::shared_ptr<bool> alive_;
};

}  // namespace

std::unique_ptr<Transport> make_fault_injector(boost::asio::io_context& io,
                                               std::unique_ptr<Transport> inner, Faults faults,
                                               FaultStats* stats_out) {
  return std::make_unique<FaultInjector>(io, std::move(inner), faults, stats_out);
}

}  // namespace vireo::transport
