#include "runtime/agent.h"

#include <boost/asio/post.hpp>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "io/sources.h"
#include "protocol/codec.h"
#include "runtime/controller_files.h"
#include "runtime/guarded.h"
#include "runtime/simulator_source.h"

namespace vireo::runtime {

using namespace vireo::protocol;
using link::steady_now_ns;

namespace {

// " (bad_tag 12, too_short 3)", or "" when nothing was rejected.
std::string by_reason(const LinkCounters& c) {
  std::ostringstream out;
  const char* separator = " (";
  for (const ReasonCount& r : c.rejected_by_reason) {
    out << separator << to_string(static_cast<DropReason>(r.reason)) << ' ' << r.count;
    separator = ", ";
  }
  if (!c.rejected_by_reason.empty()) out << ')';
  return out.str();
}

}  // namespace

Agent::Agent(AgentOptions options, std::optional<Key> key)
    : options_(std::move(options)),
      key_(key),
      signals_(io_, SIGINT, SIGTERM),
      health_timer_(io_),
      duration_timer_(io_),
      state_timer_(io_),
      health_rate_hz_(options_.health_rate_hz),
      health_meter_("health", 1.0 / options_.health_rate_hz) {}

Agent::~Agent() = default;

void Agent::log(const std::string& line) const {
  const double t = start_ns_ ? static_cast<double>(steady_now_ns() - start_ns_) / 1e9 : 0.0;
  std::fprintf(stderr, "[%9.3f] %s\n", t, line.c_str());
}

base::Result<SourcePump::Factory, std::string> Agent::prepare_source() {
  auto spec = io::parse_source_spec(options_.source);
  if (!spec) return spec.error();
  switch (spec->kind) {
    case io::SourceSpec::Kind::sim:
      return simulator_source(options_);
    case io::SourceSpec::Kind::dataset: {
      auto d = io::DatasetSource::open(spec->target);
      if (!d) return d.error();
      auto holder = std::make_shared<std::unique_ptr<io::DatasetSource>>(std::move(*d));
      return SourcePump::Factory(
          [holder]() -> base::Result<std::unique_ptr<sensor::FrameSource>, std::string> {
            return std::unique_ptr<sensor::FrameSource>(std::move(*holder));
          });
    }
    case io::SourceSpec::Kind::v4l2:
    case io::SourceSpec::Kind::video: {
      auto v = io::VideoSource::open(spec->target, spec->kind == io::SourceSpec::Kind::v4l2);
      if (!v) return v.error();
      auto holder = std::make_shared<std::unique_ptr<io::VideoSource>>(std::move(*v));
      return SourcePump::Factory(
          [holder]() -> base::Result<std::unique_ptr<sensor::FrameSource>, std::string> {
            return std::unique_ptr<sensor::FrameSource>(std::move(*holder));
          });
    }
  }
  return std::string("unreachable");
}

int Agent::run() {
  start_ns_ = steady_now_ns();
  // The source first: a bad scenario, dataset or device is one line and exit code 2, before
  // anything else is said.
  std::optional<SourcePump::Factory> factory;
  bool source_times_duration = false;  // the source's clock, not the wall's, ends the run
  if (options_.source != "none") {
    auto f = prepare_source();
    if (!f) {
      std::fprintf(stderr, "vireo-agent: %s\n", f.error().c_str());
      return 2;
    }
    factory = std::move(*f);
    source_times_duration = options_.source.rfind("v4l2:", 0) != 0;
  }
  // The controllers too: the agent never starts with a controller it could not run.
  auto controllers = load_controllers(options_.controllers_dir);
  if (!controllers) {
    std::fprintf(stderr, "vireo-agent: --controllers: %s\n", controllers.error().c_str());
    return 2;
  }
  controllers_ = std::move(*controllers);
  if (!options_.no_link) {
    auto listen = transport::parse_endpoint(options_.listen);
    if (!listen) {
      log("vireo-agent: --listen: " + listen.error());
      return 2;
    }
    link::LinkConfig config;
    config.role = Role::agent;
    config.vehicle_id = static_cast<std::uint16_t>(options_.vehicle_id);
    config.key = *key_;
    config.accept_new_peers = true;
    for (const std::string& gs : options_.gs) {
      auto e = transport::parse_endpoint(gs);
      if (!e) {
        log("vireo-agent: --gs: " + e.error());
        return 2;
      }
      config.fixed_peers.push_back(e.value());
    }
    std::unique_ptr<transport::Transport> udp;
    try {
      udp = transport::make_udp(io_, listen.value());
    } catch (const std::exception& e) {
      log("vireo-agent: cannot listen on " + options_.listen + ": " + e.what());
      return 1;
    }
    link_ = std::make_unique<link::Link>(io_, std::move(udp), config);
    link_->on_event = [this](const std::string& line) { log(line); };
    link_->on_command = [this](const link::Endpoint&, const Command& c) { return apply(c); };
    link_->on_transfer = [this](const link::Endpoint&, Transfer t) { keep_transfer(t); };
    link_->start();
    const auto local = link_->local_endpoint();
    log("listening on " + local.address().to_string() + ":" + std::to_string(local.port()) +
        ", vehicle " + std::to_string(options_.vehicle_id) + ", session " +
        std::to_string(link_->session_id()));
  } else {
    log("running without a link (--no-link)");
  }

  for (const control::SlotStatus& s : controllers_->status()) {
    log("controller " + s.slot + ": version " + std::to_string(s.version) + " (sha256 " +
        control::hex(s.sha256, 4) + ") from " + options_.controllers_dir.string());
  }
  signals_.async_wait([this](const boost::system::error_code& error, int signal) {
    if (error) return;
    log(std::string("stopping on ") + (signal == SIGINT ? "SIGINT" : "SIGTERM"));
    request_stop();
  });
  if (options_.duration_s > 0 && !source_times_duration) {
    duration_timer_.expires_after(
        std::chrono::microseconds(static_cast<std::int64_t>(options_.duration_s * 1e6)));
    duration_timer_.async_wait([this](const boost::system::error_code& error) {
      if (error) return;
      log("duration reached");
      request_stop();
    });
  }
  next_health_ns_ = steady_now_ns();
  schedule_health();

  if (factory) {
    PumpConfig pc;
    pc.realtime = options_.speed == AgentOptions::Speed::realtime;
    pc.duration_s = source_times_duration ? options_.duration_s : 0;
    pc.source_enforces_duration = options_.source == "sim";
    pc.record_dir = options_.record_dataset;
    const bool terminal = ::isatty(STDERR_FILENO);
    pc.progress = options_.progress || (!pc.realtime && terminal);
    pc.progress_terminal = terminal;
    telemetry_.on_thumbnail = [this](std::vector<std::uint8_t> bytes) {
      boost::asio::post(io_, [this, bytes = std::move(bytes)] {
        if (link_) link_->broadcast_transfer(ContentKind::thumbnail_jpeg, bytes);
      });
    };
    pump_ = std::make_unique<SourcePump>(
        std::move(*factory), pc, [this](const std::string& line) { log(line); },
        [this](int code) {
          if (code != 0) exit_code_ = code;  // keeps close_loops' 1 after a clean end
          request_stop();
        });
    pump_->on_open = [this](sensor::FrameSource& source) {
      telemetry_.open(source);
      return open_loops(source);
    };
    pump_->on_event = [this](const sensor::Event& e) { dispatch(e); };
    pump_->on_close = [this] { close_loops(); };
    pump_->start();
    schedule_state();
  }

  // The I/O thread runs the io_context; this thread owns it and joins it on the way out.
  std::thread io_thread([this] {
    if (auto what = run_guarded([this] { io_.run(); })) {
      // The link and timers are gone: stop the rest cleanly below rather than fly on blind.
      log("vireo-agent: I/O thread: " + *what);
      exit_code_ = 1;
    }
  });
  io_thread.join();
  if (pump_) pump_->stop();
  if (link_) {
    // What the link saw, for the operator and for scripts: every datagram that reached the
    // socket is in one of these lines.
    for (const auto& p : link_->peers()) {
      const auto& c = p.stats.counters;
      log(std::string("peer ") + to_string(p.role) + " " + p.endpoint.address().to_string() + ":" +
          std::to_string(p.endpoint.port()) + ": received " + std::to_string(c.received) +
          ", lost " + std::to_string(c.lost) + ", duplicated " + std::to_string(c.duplicated) +
          ", rejected " + std::to_string(c.rejected) + by_reason(c));
    }
    const auto u = link_->unknown_sources().counters;
    log("unknown sources: rejected " + std::to_string(u.rejected) + ", duplicated " +
        std::to_string(u.duplicated) + by_reason(u));
    const auto t = link_->transport_stats();
    log("socket: received " + std::to_string(t.received) + " datagrams (oversized " +
        std::to_string(t.oversized) + "), sent " + std::to_string(t.sent) + " (failed " +
        std::to_string(t.send_failed) + ")");
  }
  log("stopped");
  return exit_code_;
}

void Agent::request_stop() {
  boost::asio::post(io_, [this] {
    health_timer_.cancel();
    duration_timer_.cancel();
    state_timer_.cancel();
    signals_.cancel();
    if (link_) link_->stop();
    io_.stop();
  });
}

void Agent::schedule_health() {
  // Absolute deadlines so the rate does not drift with the time spent sending.
  next_health_ns_ += static_cast<std::int64_t>(1e9 / health_rate_hz_);
  const std::int64_t wait = std::max<std::int64_t>(0, next_health_ns_ - steady_now_ns());
  health_timer_.expires_after(std::chrono::nanoseconds(wait));
  health_timer_.async_wait([this](const boost::system::error_code& error) {
    if (error) return;
    const std::int64_t start = steady_now_ns();
    send_health();
    health_meter_.mark(start, steady_now_ns() - start);
    if (steady_now_ns() > next_health_ns_ + 1'000'000'000) next_health_ns_ = steady_now_ns();
    schedule_health();
  });
}

void Agent::send_health() {
  const std::int64_t now = steady_now_ns();
  // /proc is read once per second, not per message.
  if (last_sample_ns_ < 0 || now - last_sample_ns_ >= 1'000'000'000) {
    last_sample_ = sampler_.sample(now);
    last_sample_ns_ = now;
  }
  if (!link_) return;
  AgentHealth h;
  h.uptime_ms = static_cast<std::uint64_t>((now - start_ns_) / 1'000'000);
  h.cpu_load_pct = last_sample_.cpu_load_pct;
  h.rss_bytes = last_sample_.rss_bytes;
  h.health_rate_hz = static_cast<float>(health_rate_hz_);
  h.commands_applied = commands_applied_;
  h.loops.push_back(health_meter_.stat(now));
  {
    std::lock_guard lock(loops_mutex_);
    h.loops.insert(h.loops.end(), vision_stats_.begin(), vision_stats_.end());
  }
  if (auto t = tracking_loop()) h.loops.push_back(t->stat(now));
  h.source = telemetry_.source();
  h.cameras = telemetry_.cameras();
  h.thumbnails = telemetry_.thumbnails();
  for (const control::SlotStatus& s : controllers_->status()) {
    ControllerStatus c;
    c.slot = s.slot;
    c.version = s.version;
    c.sha256.assign(s.sha256.begin(), s.sha256.end());
    c.history = static_cast<std::uint8_t>(std::min<std::size_t>(s.history.size(), 255));
    h.controllers.push_back(std::move(c));
  }
  for (const auto& p : link_->peers()) {
    if (!p.alive) continue;
    h.link = p.stats.counters;
    link_->send(p.endpoint, h);
  }
}

std::string Agent::apply(const Command& c) {
  switch (c.kind) {
    case CommandKind::set_health_rate: {
      auto body = decode_struct<SetHealthRate>(c.body);
      if (!body) return "set_health_rate: malformed body";
      const float rate = body->rate_hz;
      if (!std::isfinite(rate) || rate < 1 || rate > 50) {
        return "set_health_rate: rate_hz " + std::to_string(rate) + " outside 1..50";
      }
      health_rate_hz_ = rate;
      health_meter_.set_period(1.0 / rate);
      next_health_ns_ = steady_now_ns();
      break;
    }
    case CommandKind::reset_link_stats:
      if (!c.body.empty()) return "reset_link_stats: takes no body";
      link_->reset_stats();
      break;
    case CommandKind::select_template: {
      auto body = decode_struct<SelectTemplate>(c.body);
      if (!body) return "select_template: malformed body";
      auto t = tracking_loop();
      if (!t) return "select_template: the source has no tracking camera";
      if (std::string why = t->select(*body); !why.empty()) return why;
      break;
    }
    case CommandKind::release_template: {
      if (!c.body.empty()) return "release_template: takes no body";
      auto t = tracking_loop();
      if (!t) return "release_template: the source has no tracking camera";
      if (std::string why = t->release(); !why.empty()) return why;
      break;
    }
    case CommandKind::set_heading_control: {
      auto body = decode_struct<SetHeadingControl>(c.body);
      if (!body || body->enabled > 1) return "set_heading_control: malformed body";
      auto t = tracking_loop();
      if (!t) return "set_heading_control: the source has no tracking camera";
      t->set_heading_control(body->enabled == 1);
      break;
    }
    case CommandKind::set_thumbnails: {
      auto body = decode_struct<SetThumbnails>(c.body);
      if (!body) return "set_thumbnails: malformed body";
      if (std::string why = telemetry_.set_thumbnails(*body); !why.empty()) return why;
      log("thumbnails: " + body->camera + ", " + std::to_string(body->max_width) + " px, quality " +
          std::to_string(body->quality) + ", " + std::to_string(body->rate_hz) + " Hz");
      break;
    }
    case CommandKind::set_controller: {
      auto body = decode_struct<SetController>(c.body);
      if (!body) return "set_controller: malformed body";
      if (std::string why = apply_controller(*body); !why.empty()) return why;
      break;
    }
    case CommandKind::rollback_controller: {
      auto body = decode_struct<RollbackController>(c.body);
      if (!body) return "rollback_controller: malformed body";
      auto running = controllers_->rollback(body->slot, body->version);
      if (!running) {
        log("controller " + body->slot + ": rollback to version " + std::to_string(body->version) +
            " rejected: " + running.error());
        return "rollback_controller: " + running.error();
      }
      log("controller " + body->slot + ": rolled back to version " + std::to_string(*running));
      break;
    }
  }
  ++commands_applied_;
  log("applied command " + std::to_string(c.command_id) + " (" + to_string(c.kind) + ")");
  return {};
}

std::string Agent::apply_controller(const SetController& c) {
  if (c.sha256.size() != 32) {
    return "set_controller: sha256 has " + std::to_string(c.sha256.size()) + " bytes, not 32";
  }
  control::Sha256 want;
  std::copy(c.sha256.begin(), c.sha256.end(), want.begin());
  auto file = std::find_if(received_files_.rbegin(), received_files_.rend(),
                           [&](const ReceivedFile& f) { return f.sha256 == want; });
  if (file == received_files_.rend()) {
    return "set_controller: no controller file with sha256 " + control::hex(want, 4) +
           "... received (transfer " + std::to_string(c.transfer_id) + " lost? send it again)";
  }
  auto version = controllers_->install(c.slot, file->text);
  if (!version) {
    log("controller " + c.slot + ": rejected (sha256 " + control::hex(want, 4) +
        "): " + version.error());
    return "set_controller: " + version.error();
  }
  log("controller " + c.slot + ": version " + std::to_string(*version) + " installed (sha256 " +
      control::hex(want, 4) + ")");
  return {};
}

void Agent::publish(Message m) {
  boost::asio::post(io_, [this, m = std::move(m)] {
    if (link_) link_->broadcast(m);
  });
}

std::shared_ptr<TrackingLoop> Agent::tracking_loop() const {
  std::lock_guard lock(loops_mutex_);
  return tracking_;
}

std::string Agent::open_loops(sensor::FrameSource& source) {
  const auto& cameras = source.cameras();
  std::string names;
  for (const auto& c : cameras) names += (names.empty() ? "" : ", ") + c.name;
  if (options_.select && sensor::camera_index(cameras, options_.select->camera) < 0) {
    return "--select: camera '" + options_.select->camera + "' is not in the source (" + names +
           ")";
  }
  const bool lockstep = options_.speed == AgentOptions::Speed::max;
  VisionLoopConfig vc;
  vc.lockstep = lockstep;
  vc.estimates_dir = options_.estimates_dir;
  if (const int omni = sensor::camera_index(cameras, "cam_omni"); omni >= 0) {
    auto loop = AttitudeLoop::create(cameras[static_cast<std::size_t>(omni)], vc,
                                     [this](const AttitudeEstimate& m) { publish(m); });
    if (!loop) return loop.error();
    attitude_ = std::move(*loop);
  }
  const int left = sensor::camera_index(cameras, "cam_left");
  const int right = sensor::camera_index(cameras, "cam_right");
  if (left >= 0 && right >= 0) {
    auto loop = StereoLoop::create(cameras[static_cast<std::size_t>(left)],
                                   cameras[static_cast<std::size_t>(right)], vc,
                                   [this](const StereoEstimate& m) { publish(m); });
    if (!loop) return loop.error();
    stereo_ = std::move(*loop);
  } else if (left >= 0 || right >= 0) {
    log(std::string("stereo: only ") + (left >= 0 ? "cam_left" : "cam_right") +
        " in the source; the stereo loop is off");
  }
  const std::string track_camera = options_.select ? options_.select->camera : "cam_track";
  const int k = sensor::camera_index(cameras, track_camera);
  if (k >= 0) {
    TrackingLoopConfig tc;
    tc.lockstep = lockstep;
    tc.estimates_dir = options_.estimates_dir;
    tc.select = options_.select;
    tc.heading_control = options_.heading_control;
    auto loop = TrackingLoop::create(
        cameras[static_cast<std::size_t>(k)], *controllers_, source.actuators(), tc,
        [this](const TrackingState& m) { publish(m); },
        [this](const std::string& line) { log(line); });
    if (!loop) return loop.error();
    std::lock_guard lock(loops_mutex_);
    tracking_ = std::move(*loop);
  }
  return {};
}

void Agent::close_loops() {
  std::shared_ptr<TrackingLoop> t;
  {
    std::lock_guard lock(loops_mutex_);
    t = std::move(tracking_);
  }
  // An estimates file that could not be written, or frames a loop threw on: said, and the run
  // ends with exit code 1 (its estimates are incomplete).
  std::vector<std::string> errors;
  if (attitude_) errors.insert(errors.end(), {attitude_->error(), attitude_->failure()});
  if (stereo_) errors.insert(errors.end(), {stereo_->error(), stereo_->failure()});
  if (t) errors.insert(errors.end(), {t->error(), t->failure()});
  for (const std::string& e : errors) {
    if (e.empty()) continue;
    log("vireo-agent: " + e);
    exit_code_ = 1;
  }
  attitude_.reset();
  stereo_.reset();
  // Destroyed here, on the source thread, while the source (its actuators) still exists;
  // an operator command holding a reference finishes first.
}

void Agent::dispatch(const sensor::Event& e) {
  telemetry_.observe(e);
  if (const auto* f = std::get_if<sensor::Frame>(&e)) {
    if (attitude_ && f->camera == attitude_->camera()) attitude_->on_frame(*f);
    if (stereo_) stereo_->on_frame(*f);
  }
  {
    // The loops' rates for AgentHealth, read on the I/O thread.
    const std::int64_t now = steady_now_ns();
    if (now - vision_stats_ns_ > 200'000'000) {
      std::vector<LoopStat> stats;
      if (attitude_) stats.push_back(attitude_->stat(now));
      if (stereo_) stats.push_back(stereo_->stat(now));
      std::lock_guard lock(loops_mutex_);
      vision_stats_ = std::move(stats);
      vision_stats_ns_ = now;
    }
  }
  auto t = tracking_loop();
  if (!t) return;
  if (const auto* f = std::get_if<sensor::Frame>(&e)) {
    if (f->camera == t->camera()) t->on_frame(*f);
  } else if (const auto* o = std::get_if<sensor::OnboardSample>(&e)) {
    t->on_onboard(*o);
  } else if (const auto* p = std::get_if<sensor::PanTiltSample>(&e)) {
    t->on_pantilt(*p);
  }
}

void Agent::keep_transfer(const Transfer& t) {
  // Only controller files are taken from a ground station, at most 256 KiB, the last 4.
  if (t.content != ContentKind::controller_json || t.data.size() > 256 * 1024) return;
  ReceivedFile f;
  f.text.assign(t.data.begin(), t.data.end());
  f.sha256 = control::sha256(f.text);
  f.transfer_id = t.transfer_id;
  received_files_.push_back(std::move(f));
  if (received_files_.size() > 4) received_files_.erase(received_files_.begin());
}

void Agent::schedule_state() {
  // Absolute deadlines, as for health: the rate does not drift with the time spent sending.
  const auto period =
      std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / options_.state_rate_hz));
  const auto now = std::chrono::steady_clock::now();
  next_state_ = next_state_ == std::chrono::steady_clock::time_point{} || next_state_ + period < now
                    ? now + period
                    : next_state_ + period;
  state_timer_.expires_at(next_state_);
  state_timer_.async_wait([this](const boost::system::error_code& error) {
    if (error) return;
    if (link_) {
      if (auto state = telemetry_.vehicle_state()) link_->broadcast(*state);
    }
    schedule_state();
  });
}

}  // namespace vireo::runtime
