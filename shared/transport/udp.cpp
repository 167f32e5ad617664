#include <boost/asio/ip/udp.hpp>

#include <array>

#include "transport/transport.h"

namespace vireo::transport {
namespace {

class UdpTransport final : public Transport {
 public:
  UdpTransport(boost::asio::io_context& io, const Endpoint& local) : socket_(io) {
    socket_.open(local.protocol());
    socket_.set_option(boost::asio::socket_base::reuse_address(false));
    socket_.bind(local);
    socket_.non_blocking(true);
  }
  ~UdpTransport() override {
    *alive_ = false;
    close();
  }

  void start(ReceiveHandler handler) override {
    handler_ = std::move(handler);
    receive();
  }

  void send(std::span<const std::uint8_t> datagram, const Endpoint& to) override {
    if (!socket_.is_open()) return;
    boost::system::error_code error;
    // Non-blocking send: a full socket buffer drops this datagram instead of stalling the loop.
    socket_.send_to(boost::asio::buffer(datagram.data(), datagram.size()), to, 0, error);
    if (error) {
      ++stats_.send_failed;
    } else {
      ++stats_.sent;
    }
  }

  Endpoint local_endpoint() const override {
    boost::system::error_code error;
    return socket_.local_endpoint(error);
  }

  void close() override {
    boost::system::error_code error;
    if (socket_.is_open()) socket_.close(error);
  }

  TransportStats stats() const override { return stats_; }

 private:
  void receive() {
    socket_.async_receive_from(
        boost::asio::buffer(buffer_), from_,
        // A completion queued before this transport was destroyed must not touch it.
        [this, alive = alive_](const boost::system::error_code& error, std::size_t n) {
          if (!*alive || error == boost::asio::error::operation_aborted || !socket_.is_open()) {
            return;
          }
          if (!error) {
            ++stats_.received;
            if (n >= buffer_.size()) {
              ++stats_.oversized;  // may have been truncated by the kernel
            } else if (handler_) {
              handler_({buffer_.data(), n}, from_);
            }
          }
          // ICMP port-unreachable surfaces here as an error on Linux; keep listening.
          receive();
        });
  }

  boost::asio::ip::udp::socket socket_;
  ReceiveHandler handler_;
  Endpoint from_;
  // One byte more than the largest valid datagram, so an oversized one is recognised.
  std::array<std::uint8_t, 2048> buffer_{};
  TransportStats stats_;
  std::shared_ptr<bool> alive_ = std::make_shared<bool>(true);
};

}  // namespace

std::unique_ptr<Transport> make_udp(boost::asio::io_context& io, const Endpoint& local) {
  return std::make_unique<UdpTransport>(io, local);
}

}  // namespace vireo::transport
