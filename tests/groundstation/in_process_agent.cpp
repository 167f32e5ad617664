#include "in_process_agent.h"

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>

#include <chrono>
#include <exception>
#include <future>
#include <thread>

#include "link/link.h"

namespace vireo::gstest {

struct InProcessAgent::State {
  boost::asio::io_context io;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work{io.get_executor()};
  std::unique_ptr<link::Link> link;
  boost::asio::steady_timer health_timer{io};
  std::int64_t start_ns = 0;
  std::uint32_t sent = 0;
  std::thread thread;

  void schedule_health() {
    health_timer.expires_after(std::chrono::milliseconds(100));
    health_timer.async_wait([this](const boost::system::error_code& error) {
      if (error || !link) return;
      protocol::AgentHealth h;
      h.uptime_ms = static_cast<std::uint64_t>((link::steady_now_ns() - start_ns) / 1'000'000);
      h.health_rate_hz = 10;
      h.loops.push_back({"health", 10.f, 100.f, 0});
      for (const auto& p : link->peers()) {
        if (!p.alive) continue;
        h.link = p.stats.counters;
        link->send(p.endpoint, h);
      }
      schedule_health();
    });
  }
};

InProcessAgent::InProcessAgent(const protocol::Key& key, std::uint16_t port)
    : s_(std::make_unique<State>()) {
  s_->thread = std::thread([this] { s_->io.run(); });
  std::promise<void> started;
  boost::asio::post(s_->io, [this, key, port, &started] {
    try {
      link::LinkConfig config;
      config.role = protocol::Role::agent;
      config.key = key;
      config.accept_new_peers = true;
      auto udp = transport::make_udp(
          s_->io, transport::Endpoint(boost::asio::ip::make_address("127.0.0.1"), port));
      s_->link = std::make_unique<link::Link>(s_->io, std::move(udp), config);
      s_->link->on_command = [](const link::Endpoint&, const protocol::Command&) {
        return std::string("the in-process test agent takes no commands");
      };
      s_->link->start();
      s_->start_ns = link::steady_now_ns();
      port_ = s_->link->local_endpoint().port();
      session_id_ = s_->link->session_id();
      s_->schedule_health();
      started.set_value();
    } catch (...) {
      started.set_exception(std::current_exception());
    }
  });
  try {
    started.get_future().get();
  } catch (...) {
    s_->work.reset();
    s_->thread.join();
    throw;
  }
}

InProcessAgent::~InProcessAgent() {
  boost::asio::post(s_->io, [this] {
    s_->health_timer.cancel();
    if (s_->link) s_->link->stop();
    // Destroyed after the completions already queued for its socket and timer.
    boost::asio::post(s_->io, [this] { s_->link.reset(); });
  });
  s_->work.reset();
  s_->thread.join();
}

}  // namespace vireo::gstest
