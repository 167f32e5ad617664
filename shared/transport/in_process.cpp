#include <boost/asio/post.hpp>

#include <vector>

#include "transport/transport.h"

namespace vireo::transport {
namespace {

// Shared by both ends so a datagram posted to a closed or destroyed end is dropped safely.
struct Wire {
  struct End {
    ReceiveHandler handler;
    bool open = true;
    TransportStats stats;
  };
  End ends[2];
};

class InProcessEnd final : public Transport {
 public:
  InProcessEnd(boost::asio::io_context& io, std::shared_ptr<Wire> wire, int self)
      : io_(io), wire_(std::move(wire)), self_(self) {}
  ~InProcessEnd() override { close(); }

  void start(ReceiveHandler handler) override { wire_->ends[self_].handler = std::move(handler); }

  void send(std::span<const std::uint8_t> datagram, const Endpoint&) override {
    Wire::End& me = wire_->ends[self_];
    if (!me.open) return;
    ++me.stats.sent;
    boost::asio::post(io_, [wire = wire_, peer = 1 - self_, from = address(self_),
                            copy = std::vector<std::uint8_t>(datagram.begin(), datagram.end())] {
      Wire::End& end = wire->ends[peer];
      if (!end.open || !end.handler) return;
      ++end.stats.received;
      end.handler(copy, from);
    });
  }

  Endpoint local_endpoint() const override { return address(self_); }
  void close() override {
    wire_->ends[self_].open = false;
    wire_->ends[self_].handler = nullptr;
  }
  TransportStats stats() const override { return wire_->ends[self_].stats; }

  static Endpoint address(int end) {
    return {boost::asio::ip::address_v4::loopback(), static_cast<unsigned short>(1 + end)};
  }

 private:
  boost::asio::io_context& io_;
  std::shared_ptr<Wire> wire_;
  int self_;
};

}  // namespace

InProcessPair make_in_process_pair(boost::asio::io_context& io) {
  auto wire = std::make_shared<Wire>();
  return {std::make_unique<InProcessEnd>(io, wire, 0), std::make_unique<InProcessEnd>(io, wire, 1)};
}

}  // namespace vireo::transport
