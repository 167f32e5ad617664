#include "agent/lossy_proxy.h"

#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace vireo::testing {
namespace {

sockaddr_in loopback(std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

int bound_socket() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error(std::string("lossy proxy: socket: ") + std::strerror(errno));
  // Room for a burst of thumbnail chunks while the proxy thread waits for a core.
  const int size = 4 << 20;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &size, sizeof size);
  const sockaddr_in any = loopback(0);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&any), sizeof any) != 0) {
    ::close(fd);
    throw std::runtime_error(std::string("lossy proxy: bind: ") + std::strerror(errno));
  }
  return fd;
}

std::uint16_t port_of(int fd) {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  return ntohs(a.sin_port);
}

bool same(const sockaddr_in& a, const sockaddr_in& b) {
  return a.sin_port == b.sin_port && a.sin_addr.s_addr == b.sin_addr.s_addr;
}

}  // namespace

LossyProxy::LossyProxy(std::uint16_t agent_port, ProxyFaults faults)
    : faults_(faults), agent_(loopback(agent_port)) {
  front_fd_ = bound_socket();
  back_fd_ = bound_socket();
  front_port_ = port_of(front_fd_);
  // Independent streams per direction: the faults one way do not depend on traffic the other.
  up_.rng.seed(faults.seed);
  down_.rng.seed(faults.seed ^ 0x9e3779b97f4a7c15ull);
  up_.out_fd = back_fd_;
  up_.to = agent_;
  up_.to_known = true;
  down_.out_fd = front_fd_;
  thread_ = std::thread([this] { run(); });
}

LossyProxy::~LossyProxy() {
  stop_ = true;
  thread_.join();
  ::close(front_fd_);
  ::close(back_fd_);
}

ProxyDirectionStats LossyProxy::to_agent() const {
  std::lock_guard lock(mutex_);
  return up_.stats;
}

ProxyDirectionStats LossyProxy::to_ground() const {
  std::lock_guard lock(mutex_);
  return down_.stats;
}

void LossyProxy::set_faulty(bool on) {
  std::lock_guard lock(mutex_);
  faulty_ = on;
}

bool LossyProxy::chance(Direction& d, double p) {
  return p > 0 && std::uniform_real_distribution<double>(0, 1)(d.rng) < p;
}

void LossyProxy::send(Direction& d, const std::vector<std::uint8_t>& bytes, int copies) {
  for (int i = 0; i < copies; ++i) {
    // Non-blocking; a full socket buffer is one more loss, as on a real link.
    if (::sendto(d.out_fd, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&d.to),
                 sizeof d.to) >= 0 &&
        faulty_) {
      ++d.stats.sent;
    }
  }
}

void LossyProxy::forward(Direction& d, const std::uint8_t* data, std::size_t n) {
  if (!faulty_) {
    for (const Held& h : d.held) send(d, h.bytes, h.copies);
    d.held.clear();
    send(d, {data, data + n}, 1);
    return;
  }
  ++d.stats.received;
  if (chance(d, faults_.loss)) {
    ++d.stats.dropped;
    return;
  }
  const int copies = chance(d, faults_.duplicate) ? 2 : 1;
  if (copies == 2) ++d.stats.duplicated;
  std::vector<std::uint8_t> bytes(data, data + n);
  if (chance(d, faults_.reorder)) {
    ++d.stats.held;
    d.held.push_back(
        {std::move(bytes), copies, std::chrono::steady_clock::now() + faults_.max_hold});
    return;
  }
  send(d, bytes, copies);
  // Everything held goes out behind this one: reordered.
  for (const Held& h : d.held) {
    send(d, h.bytes, h.copies);
    ++d.stats.overtaken;
  }
  d.held.clear();
}

void LossyProxy::release_due(Direction& d, std::chrono::steady_clock::time_point now) {
  while (!d.held.empty() && d.held.front().release_at <= now) {
    send(d, d.held.front().bytes, d.held.front().copies);
    d.held.pop_front();
  }
}

void LossyProxy::run() {
  std::array<std::uint8_t, 65536> buffer{};
  while (!stop_) {
    pollfd fds[2] = {{front_fd_, POLLIN, 0}, {back_fd_, POLLIN, 0}};
    ::poll(fds, 2, 5);  // short: held datagrams are released on time, stop_ is seen promptly
    std::lock_guard lock(mutex_);
    for (int k = 0; k < 2; ++k) {
      if (!(fds[k].revents & POLLIN)) continue;
      // Drain the socket: many datagrams may be waiting after a scheduling delay.
      while (true) {
        sockaddr_in from{};
        socklen_t len = sizeof from;
        const ssize_t n = ::recvfrom(fds[k].fd, buffer.data(), buffer.size(), 0,
                                     reinterpret_cast<sockaddr*>(&from), &len);
        if (n < 0) break;
        if (k == 0) {
          // The ground station: the first sender on the front port (a test has one).
          if (!down_.to_known) {
            down_.to = from;
            down_.to_known = true;
          }
          if (!same(from, down_.to)) continue;
          forward(up_, buffer.data(), static_cast<std::size_t>(n));
        } else {
          if (!same(from, agent_) || !down_.to_known) continue;
          forward(down_, buffer.data(), static_cast<std::size_t>(n));
        }
      }
    }
    const auto now = std::chrono::steady_clock::now();
    release_due(up_, now);
    release_due(down_, now);
  }
}

}  // namespace vireo::testing
