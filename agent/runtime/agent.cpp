#include "runtime/agent.h"

#include <boost/asio/post.hpp>

#include <csignal>
#include <cstdio>
#include <thread>
#include <utility>

#include <unistd.h>

#include "io/sources.h"
#include "runtime/controller_files.h"
#include "runtime/guarded.h"
#include "runtime/simulator_source.h"

namespace vireo::runtime {

using namespace vireo::protocol;
using link::steady_now_ns;

Agent::Agent(AgentOptions options, std::optional<Key> key, SourceDecorator decorate)
    : options_(std::move(options)),
      key_(key),
      decorate_(std::move(decorate)),
      signals_(io_, SIGINT, SIGTERM),
      duration_timer_(io_),
      loops_(
          options_, [this](Message m) { publish(std::move(m)); },
          [this](const std::string& line) { log(line); }),
      publisher_(io_, options_, telemetry_, loops_) {
  publisher_.on_health = [this](AgentHealth h) { deliver_health(std::move(h)); };
  publisher_.on_state = [this](const VehicleState& s) { deliver(s); };
}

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
    if (decorate_) {
      factory = [inner = std::move(*factory), decorate = decorate_]()
          -> base::Result<std::unique_ptr<sensor::FrameSource>, std::string> {
        auto source = inner();
        if (!source) return source;
        return decorate(std::move(*source));
      };
    }
    source_times_duration = options_.source.rfind("v4l2:", 0) != 0;
  }
  // The controllers too: the agent never starts with a controller it could not run.
  auto controllers = load_controllers(options_.controllers_dir);
  if (!controllers) {
    std::fprintf(stderr, "vireo-agent: --controllers: %s\n", controllers.error().c_str());
    return 2;
  }
  controllers_ = std::move(*controllers);
  if (const int code = open_link(); code != 0) return code;
  for (const control::SlotStatus& s : controllers_->status()) {
    log("controller " + s.slot + ": version " + std::to_string(s.version) + " (sha256 " +
        control::hex(s.sha256, 4) + ") from " + options_.controllers_dir.string());
  }
  watch_for_stop(source_times_duration);
  publisher_.start_health(start_ns_, *controllers_);
  if (factory) start_source(std::move(*factory), source_times_duration);

  run_io();
  if (pump_) pump_->stop();
  if (link_) link_->log_summary();
  log("stopped");
  return exit_code_;
}

int Agent::open_link() {
  if (options_.no_link) {
    log("running without a link (--no-link)");
    return 0;
  }
  auto opened =
      AgentLink::open(io_, options_, *key_, {publisher_, telemetry_, loops_, *controllers_},
                      [this](const std::string& line) { log(line); });
  if (!opened) return opened.error();
  link_ = std::move(*opened);
  return 0;
}

void Agent::watch_for_stop(bool source_times_duration) {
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
}

void Agent::start_source(SourcePump::Factory factory, bool source_times_duration) {
  PumpConfig pc;
  pc.realtime = options_.speed == AgentOptions::Speed::realtime;
  pc.duration_s = source_times_duration ? options_.duration_s : 0;
  pc.source_enforces_duration = options_.source == "sim";
  pc.record_dir = options_.record_dataset;
  const bool terminal = ::isatty(STDERR_FILENO);
  pc.progress = options_.progress || (!pc.realtime && terminal);
  pc.progress_terminal = terminal;
  telemetry_.on_thumbnail = [this](std::vector<std::uint8_t> bytes) {
    boost::asio::post(io_, [this, bytes = std::move(bytes)] { deliver_thumbnail(bytes); });
  };
  pump_ = std::make_unique<SourcePump>(
      std::move(factory), pc, [this](const std::string& line) { log(line); },
      [this](int code) {
        if (code != 0) exit_code_ = code;  // keeps on_close's 1 after a clean end
        request_stop();
      });
  pump_->on_open = [this](sensor::FrameSource& source) {
    telemetry_.open(source);
    return loops_.open(source, *controllers_);
  };
  pump_->on_event = [this](const sensor::Event& e) { on_source_event(e); };
  pump_->on_close = [this] {
    // Estimates a loop could not write or frames it threw on: the run ends with exit code 1.
    if (!loops_.close()) exit_code_ = 1;
  };
  pump_->start();
  publisher_.start_state();
}

void Agent::run_io() {
  // The I/O thread runs the io_context; this thread owns it and joins it on the way out.
  std::thread io_thread([this] {
    if (auto what = run_guarded([this] { io_.run(); })) {
      // The link and timers are gone: stop the rest cleanly below rather than fly on blind.
      log("vireo-agent: I/O thread: " + *what);
      exit_code_ = 1;
    }
  });
  io_thread.join();
}

void Agent::request_stop() {
  boost::asio::post(io_, [this] {
    publisher_.stop();
    duration_timer_.cancel();
    signals_.cancel();
    if (link_) link_->stop();
    io_.stop();
  });
}

void Agent::on_source_event(const sensor::Event& e) {
  telemetry_.observe(e);
  loops_.dispatch(e);
}

void Agent::publish(Message m) {
  boost::asio::post(io_, [this, m = std::move(m)] { deliver(m); });
}

void Agent::deliver(const Message& m) {
  if (link_) link_->broadcast(m);
}

void Agent::deliver_health(AgentHealth h) {
  if (link_) link_->send_health(std::move(h));
}

void Agent::deliver_thumbnail(const std::vector<std::uint8_t>& bytes) {
  if (link_) link_->broadcast_transfer(ContentKind::thumbnail_jpeg, bytes);
}

}  // namespace vireo::runtime
