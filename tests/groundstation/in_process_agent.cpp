#include "in_process_agent.h"

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>

#include <QBuffer>
#include <QImage>
#include <QPainter>

#include <chrono>
#include <cmath>
#include <exception>
#include <future>
#include <mutex>
#include <numbers>
#include <thread>

#include "link/link.h"
#include "protocol/codec.h"
#include "protocol/thumbnail.h"

namespace vireo::gstest {

namespace {

using Clock = boost::asio::steady_timer::clock_type;

float wrap_rad(double a) {
  return static_cast<float>(std::remainder(a, 2 * std::numbers::pi));
}

/// A picture that is the same every time: four coloured quadrants (red, green, blue, white).
std::vector<std::uint8_t> make_jpeg(int width, int height, int quality) {
  QImage image(width, height, QImage::Format_RGB32);
  QPainter p(&image);
  p.fillRect(0, 0, width / 2, height / 2, QColor(220, 30, 30));
  p.fillRect(width / 2, 0, width - width / 2, height / 2, QColor(30, 200, 30));
  p.fillRect(0, height / 2, width / 2, height - height / 2, QColor(30, 30, 220));
  p.fillRect(width / 2, height / 2, width - width / 2, height - height / 2, Qt::white);
  p.end();
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  image.save(&buffer, "JPEG", quality);
  return {bytes.begin(), bytes.end()};
}

}  // namespace

struct InProcessAgent::State {
  boost::asio::io_context io;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work{io.get_executor()};
  std::unique_ptr<link::Link> link;
  boost::asio::steady_timer health_timer{io};
  boost::asio::steady_timer state_timer{io};
  boost::asio::steady_timer thumbnail_timer{io};
  InProcessAgentOptions options;
  std::int64_t start_ns = 0;
  std::uint32_t commands_applied = 0;
  std::thread thread;
  // io thread only:
  protocol::ThumbnailInfo info;
  std::vector<std::uint8_t> jpeg;
  std::uint64_t frame_sequence = 0;
  Clock::time_point next_thumbnail;
  std::uint64_t thumbnail_generation = 0;  // bumped by apply_thumbnails (io thread only)
  Clock::time_point next_state;
  // any thread:
  mutable std::mutex mutex;
  std::vector<protocol::SetThumbnails> commands;
  std::uint64_t thumbnails_sent = 0;
  std::uint64_t states_sent = 0;

  const protocol::CameraDesc* camera(const std::string& name) const {
    for (const auto& c : options.cameras) {
      if (c.name == name) return &c;
    }
    return nullptr;
  }

  void schedule_health() {
    health_timer.expires_after(std::chrono::milliseconds(100));
    health_timer.async_wait([this](const boost::system::error_code& error) {
      if (error || !link) return;
      protocol::AgentHealth h;
      h.uptime_ms = static_cast<std::uint64_t>((link::steady_now_ns() - start_ns) / 1'000'000);
      h.health_rate_hz = 10;
      h.commands_applied = commands_applied;
      h.loops.push_back({"health", 10.f, 100.f, 0});
      h.source = "in-process test agent";
      h.cameras = options.cameras;
      h.thumbnails = options.thumbnails;
      for (const auto& p : link->peers()) {
        if (!p.alive) continue;
        h.link = p.stats.counters;
        link->send(p.endpoint, h);
      }
      schedule_health();
    });
  }

  void schedule_state() {
    next_state += std::chrono::milliseconds(kStatePeriodMs);  // absolute: no drift
    state_timer.expires_at(next_state);
    state_timer.async_wait([this](const boost::system::error_code& error) {
      if (error || !link) return;
      std::uint64_t n;
      {
        std::lock_guard lock(mutex);
        n = states_sent++;
      }
      link->broadcast(state_at(n));
      schedule_state();
    });
  }

  /// (Re)encodes the picture for the current settings and restarts the thumbnail timer.
  void apply_thumbnails() {
    // A wait that already completed is not cancelled: its handler still runs, and must not
    // start a second chain (or one at rate 0) beside the new settings.
    ++thumbnail_generation;
    thumbnail_timer.cancel();
    const protocol::CameraDesc* c = camera(options.thumbnails.camera);
    if (!c || options.thumbnails.rate_hz <= 0) return;
    const int width = std::min<int>(options.thumbnails.max_width, c->width);
    const int height = static_cast<int>(std::lround(double(c->height) * width / c->width));
    info = {};
    info.camera = c->name;
    info.full_width = c->width;
    info.full_height = c->height;
    info.width = static_cast<std::uint16_t>(width);
    info.height = static_cast<std::uint16_t>(height);
    info.encode_us = options.encode_us;
    jpeg = make_jpeg(width, height, options.thumbnails.quality);
    next_thumbnail = Clock::now();
    schedule_thumbnail();
  }

  void schedule_thumbnail() {
    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(1.0 / options.thumbnails.rate_hz));
    next_thumbnail += period;
    thumbnail_timer.expires_at(next_thumbnail);
    thumbnail_timer.async_wait(
        [this, generation = thumbnail_generation](const boost::system::error_code& error) {
          if (error || !link || generation != thumbnail_generation) return;
          info.frame_sequence = ++frame_sequence;
          info.stamp_ns = static_cast<std::int64_t>(frame_sequence) * 50'000'000;
          link->broadcast_transfer(protocol::ContentKind::thumbnail_jpeg,
                                   protocol::encode_thumbnail(info, jpeg));
          {
            std::lock_guard lock(mutex);
            ++thumbnails_sent;
          }
          schedule_thumbnail();
        });
  }

  std::string on_command(const protocol::Command& c) {
    if (c.kind != protocol::CommandKind::set_thumbnails)
      return "the in-process test agent takes set_thumbnails only";
    auto body = protocol::decode_struct<protocol::SetThumbnails>(c.body);
    if (!body) return "set_thumbnails: malformed body";
    {
      std::lock_guard lock(mutex);
      commands.push_back(*body);
    }
    if (!camera(body->camera)) {
      std::string names;
      for (const auto& cam : options.cameras) names += (names.empty() ? "" : ", ") + cam.name;
      return "set_thumbnails: camera '" + body->camera + "' unknown (" + names + ")";
    }
    options.thumbnails = *body;
    ++commands_applied;
    apply_thumbnails();
    return "";
  }
};

protocol::VehicleState InProcessAgent::state_at(std::uint64_t n) {
  constexpr double kDeg = std::numbers::pi / 180;
  const double t = static_cast<double>(n) * kStatePeriodMs / 1000.0;
  protocol::VehicleState v;
  v.stamp_ns = static_cast<std::int64_t>(n) * kStatePeriodMs * 1'000'000;
  v.onboard.valid = 1;
  v.onboard.roll_rad = 0.1f;
  v.onboard.pitch_rad = -0.05f;
  v.onboard.yaw_rad = wrap_rad((170 + 40 * t) * kDeg);
  v.onboard.down_m = static_cast<float>(-12.5 + 0.1 * t);
  v.truth.valid = 1;
  v.truth.roll_rad = 0.12f;
  v.truth.pitch_rad = -0.04f;
  v.truth.yaw_rad = wrap_rad((171 + 40 * t) * kDeg);
  v.truth.down_m = -12.0f;
  return v;
}

InProcessAgent::InProcessAgent(const protocol::Key& key, std::uint16_t port,
                               InProcessAgentOptions options)
    : s_(std::make_unique<State>()) {
  s_->options = std::move(options);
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
      s_->link->on_command = [this](const link::Endpoint&, const protocol::Command& c) {
        return s_->on_command(c);
      };
      s_->link->start();
      s_->start_ns = link::steady_now_ns();
      port_ = s_->link->local_endpoint().port();
      session_id_ = s_->link->session_id();
      s_->schedule_health();
      if (s_->options.vehicle_state) {
        s_->next_state = Clock::now();
        s_->schedule_state();
      }
      s_->apply_thumbnails();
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
    s_->state_timer.cancel();
    s_->thumbnail_timer.cancel();
    if (s_->link) s_->link->stop();
    // Destroyed after the completions already queued for its socket and timers.
    boost::asio::post(s_->io, [this] { s_->link.reset(); });
  });
  s_->work.reset();
  s_->thread.join();
}

void InProcessAgent::sendCorruptThumbnail(Corruption kind) {
  std::promise<void> done;
  boost::asio::post(s_->io, [this, kind, &done] {
    protocol::ThumbnailInfo info = s_->info;
    info.camera = s_->options.thumbnails.camera;
    info.width = 320;
    info.height = 240;
    info.frame_sequence = 999999;
    const std::vector<std::uint8_t> garbage(3000, 0x5a);
    std::vector<std::uint8_t> bytes = protocol::encode_thumbnail(info, garbage);
    if (kind == Corruption::bad_header) bytes.resize(bytes.size() - 1000);
    if (s_->link) s_->link->broadcast_transfer(protocol::ContentKind::thumbnail_jpeg, bytes);
    done.set_value();
  });
  done.get_future().get();
}

void InProcessAgent::setThumbnails(const protocol::SetThumbnails& settings) {
  std::promise<void> done;
  boost::asio::post(s_->io, [this, settings, &done] {
    s_->options.thumbnails = settings;
    s_->apply_thumbnails();
    done.set_value();
  });
  done.get_future().get();
}

std::vector<protocol::SetThumbnails> InProcessAgent::thumbnailCommands() const {
  std::lock_guard lock(s_->mutex);
  return s_->commands;
}

std::uint64_t InProcessAgent::thumbnailsSent() const {
  std::lock_guard lock(s_->mutex);
  return s_->thumbnails_sent;
}

std::uint64_t InProcessAgent::statesSent() const {
  std::lock_guard lock(s_->mutex);
  return s_->states_sent;
}

}  // namespace vireo::gstest
