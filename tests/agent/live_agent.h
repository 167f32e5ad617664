/// @file
/// A test fixture: the real vireo-agent on an ephemeral loopback port with a fresh key, and a
/// test ground station talking to it.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "agent/agent_process.h"
#include "agent/ground_station.h"
#include "protocol/auth.h"

namespace vireo::testing {

// An agent on an ephemeral loopback port with a fresh key, and a ground station talking to it.
class LiveAgent : public ::testing::Test {
 protected:
  void SetUp() override {
    auto k = protocol::generate_key_file(dir_ / "link.key");
    ASSERT_TRUE(k.ok()) << k.error();
    key_ = k.value();
  }

  void start(std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"--key", (dir_ / "link.key").string(), "--listen", "127.0.0.1:0"};
    args.insert(args.end(), extra.begin(), extra.end());
    agent_ = std::make_unique<AgentProcess>(args);
    port_ = agent_->wait_for_port();
    ASSERT_NE(port_, 0) << agent_->stderr_text();
    gs_ = std::make_unique<GroundStation>(
        link::Endpoint(boost::asio::ip::make_address("127.0.0.1"), port_), key_);
  }

  void TearDown() override {
    gs_.reset();
    agent_.reset();  // SIGKILL if still running
  }

  // AgentHealth messages per second over `window`, counted from now.
  double health_rate(std::chrono::milliseconds window) {
    const std::int64_t from = link::steady_now_ns();
    std::this_thread::sleep_for(window);
    const std::int64_t to = link::steady_now_ns();
    return static_cast<double>(gs_->health_between(from, to)) /
           (static_cast<double>(to - from) / 1e9);
  }

  TempDir dir_;
  protocol::Key key_{};
  std::unique_ptr<AgentProcess> agent_;
  std::uint16_t port_ = 0;
  std::unique_ptr<GroundStation> gs_;
};

}  // namespace vireo::testing
