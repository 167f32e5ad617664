#include "runtime/agent.h"

#include <boost/asio/post.hpp>

#include <csignal>
#include <cstdio>
#include <thread>
#include <utility>

#include <unistd.h>

#include "io/sources.h"
#include "protocol/thumbnail.h"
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
  loops_.on_scripted_select = [this](const ScriptedSelect& s, const sensor::Frame& f,
                                     const std::string& why) {
    if (flight_log_) flight_log_->scripted_select(s, f.stamp_ns, why);
  };
  // Probation watches each controller tick on the tracking worker itself (probation_watch.h).
  loops_.on_tracking_tick = [this](const sensor::Frame&, const tracking::TrackResult& r,
                                   const control::ServoTick& t) {
    ProbationWatch::Tick tick;
    tick.target = static_cast<control::TargetState>(r.state == tracking::TrackState::tracking   ? 1
                                                    : r.state == tracking::TrackState::coasting ? 2
                                                    : r.state == tracking::TrackState::lost     ? 3
                                                                                            : 0);
    tick.err_u_px = t.err_u_px;
    tick.err_v_px = t.err_v_px;
    tick.bearing_u_px = t.bearing_u_px;
    tick.heading_engaged = t.heading_engaged;
    if (probation_) probation_->on_tick(tick, steady_now_ns());
  };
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
  probation_ = std::make_unique<ProbationWatch>(
      *controllers_,
      [this](const ProbationStatus& s, bool rolled_back) { on_probation(s, rolled_back); },
      [this](const std::string& line) { log(line); });
  if (const int code = open_link(); code != 0) return code;
  if (const int code = open_flight_log(); code != 0) return code;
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
  if (flight_log_) {
    std::string why;
    {
      std::lock_guard lock(stop_mutex_);
      why = stop_reason_;
    }
    flight_log_->close(why);
    const protocol::RecordingStatus r = flight_log_->status();
    log("flight log " + r.file + ": " + std::to_string(r.messages) + " messages, " +
        std::to_string(r.bytes) + " bytes" +
        (r.dropped ? ", " + std::to_string(r.dropped) + " dropped" : std::string()) +
        (r.error.empty() ? std::string() : "; " + r.error));
  }
  log("stopped");
  return exit_code_;
}

int Agent::open_flight_log() {
  // A size limit on the process (ulimit -f) must fail the log's writes, not kill the flight.
  std::signal(SIGXFSZ, SIG_IGN);
  const auto file = flight_log_path(options_, std::chrono::system_clock::now());
  if (!file) {
    log("no flight log (--no-log)");
    return 0;
  }
  FlightLog::Identity id;
  id.agent_version = options_.version;
  id.command_line = options_.command_line;
  id.source = options_.source;
  id.scenario = options_.scenario;
  id.seed = options_.seed;
  id.log_thumbnails = describe(options_.log_thumbnails);
  if (key_) {
    const std::string_view bytes(reinterpret_cast<const char*>(key_->data()), key_->size());
    id.key_id = control::hex(control::sha256(bytes), 8);
  }
  auto opened = FlightLog::open(*file, id);
  if (!opened) {
    if (options_.log_file) {
      std::fprintf(stderr, "vireo-agent: --log: %s\n", opened.error().c_str());
      return 2;
    }
    log_problem_ = opened.error();
    log("warning: no flight log: " + log_problem_ +
        " (the flight goes on; --log-dir picks "
        "another folder)");
    return 0;
  }
  flight_log_ = std::move(*opened);
  log("flight log: " + flight_log_->file().string());
  for (const control::SlotStatus& s : controllers_->status()) {
    flight_log_->controller(s.slot, s.version, control::hex(s.sha256),
                            controllers_->file(s.slot, s.version),
                            "from " + options_.controllers_dir.string());
  }
  return 0;
}

int Agent::open_link() {
  if (options_.no_link) {
    log("running without a link (--no-link)");
    return 0;
  }
  auto opened = AgentLink::open(io_, options_, *key_,
                                {publisher_, telemetry_, loops_, *controllers_, *probation_},
                                [this](const std::string& line) { log(line); });
  if (!opened) return opened.error();
  link_ = std::move(*opened);
  link_->on_command_done = [this](const Command& c, const std::string& outcome) {
    on_command_done(c, outcome);
  };
  return 0;
}

void Agent::watch_for_stop(bool source_times_duration) {
  signals_.async_wait([this](const boost::system::error_code& error, int signal) {
    if (error) return;
    const std::string why = std::string("stopping on ") + (signal == SIGINT ? "SIGINT" : "SIGTERM");
    log(why);
    set_stop_reason(why);
    request_stop();
  });
  if (options_.duration_s > 0 && !source_times_duration) {
    duration_timer_.expires_after(
        std::chrono::microseconds(static_cast<std::int64_t>(options_.duration_s * 1e6)));
    duration_timer_.async_wait([this](const boost::system::error_code& error) {
      if (error) return;
      log("duration reached");
      set_stop_reason("duration reached");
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
  if (flight_log_ && options_.log_thumbnails) {
    const LogThumbnails& t = *options_.log_thumbnails;
    SetThumbnails s;
    s.rate_hz = static_cast<float>(t.rate_hz);
    s.max_width = static_cast<std::uint16_t>(t.max_width);
    s.quality = static_cast<std::uint8_t>(t.quality);
    telemetry_.set_log_thumbnails(s);
    // The recorder queues from any thread: no hop through the I/O thread.
    telemetry_.on_log_thumbnail = [this](std::vector<std::uint8_t> bytes) {
      flight_log_->thumbnail(bytes);
    };
  }
  pump_ = std::make_unique<SourcePump>(
      std::move(factory), pc,
      [this](const std::string& line) {
        log(line);
        std::lock_guard lock(stop_mutex_);
        if (line.rfind("vireo-agent: ", 0) == 0) last_source_error_ = line.substr(13);
        if (line == "duration reached") stop_reason_ = line;
      },
      [this](int code) {
        if (code != 0) exit_code_ = code;  // keeps on_close's 1 after a clean end
        std::lock_guard lock(stop_mutex_);
        if (flight_log_ && (code != 0 || stop_reason_ != "duration reached")) {
          recorder::LogEvent e;
          e.kind = code == 0 ? "source_ended" : "source_failed";
          e.reason = code == 0 ? "" : last_source_error_;
          e.text = code == 0 ? "the source ended" : "the source failed: " + last_source_error_;
          stop_reason_ = e.text;
          flight_log_->event(std::move(e));
        }
        request_stop();
      });
  pump_->on_open = [this](sensor::FrameSource& source) {
    telemetry_.open(source);
    if (flight_log_) flight_log_->source_opened(source);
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
  if (flight_log_) {
    const bool state = std::holds_alternative<sensor::OnboardSample>(e) ||
                       std::holds_alternative<sensor::TruthSample>(e);
    flight_log_->source_event(e, state ? telemetry_.vehicle_state() : std::nullopt);
  }
  loops_.dispatch(e);
}

void Agent::publish(Message m) {
  boost::asio::post(io_, [this, m = std::move(m)] { deliver(m); });
}

void Agent::deliver(const Message& m) {
  if (flight_log_) flight_log_->message(m);
  if (link_) link_->broadcast(m);
}

void Agent::deliver_health(AgentHealth h) {
  watch_log_and_peers(h);
  const std::int64_t now = steady_now_ns();
  if (link_) {
    bool any_alive = false;
    for (const auto& [who, alive] : link_->peer_liveness()) any_alive = any_alive || alive;
    probation_->on_link(any_alive, now);
  }
  // Repeated while it runs and for a while after, so a lost datagram loses no verdict.
  for (const ProbationStatus& s : probation_->tick(now)) {
    if (link_) link_->broadcast(s);
    if (flight_log_) flight_log_->message(s);
  }
  if (link_) link_->send_health(std::move(h));
}

void Agent::on_probation(const ProbationStatus& s, bool rolled_back) {
  // From the tracking worker or the I/O thread: the link is the I/O thread's.
  boost::asio::post(io_, [this, s] {
    if (link_) link_->broadcast(s);
  });
  if (!flight_log_) return;
  flight_log_->message(s);
  static constexpr const char* kResult[] = {"", "on_probation", "kept", "rolled_back", "ended"};
  recorder::LogEvent e;
  e.kind = "probation";
  e.slot = s.slot;
  e.version = s.version;
  e.result = kResult[s.state <= 4 ? s.state : 0];
  e.reason = s.reason;
  e.text = "controller " + s.slot + ": version " + std::to_string(s.version) + " " +
           (s.state == 1 ? "on probation for " + std::to_string(static_cast<int>(s.window_s)) + " s"
                         : e.result + (s.reason.empty() ? "" : ": " + s.reason));
  flight_log_->event(std::move(e));
  if (!rolled_back) return;
  for (const control::SlotStatus& st : controllers_->status()) {
    if (st.slot != s.slot) continue;
    flight_log_->controller(
        st.slot, st.version, control::hex(st.sha256), controllers_->file(st.slot, st.version),
        "running again: version " + std::to_string(s.version) + " failed its probation");
  }
}

void Agent::deliver_thumbnail(const std::vector<std::uint8_t>& bytes) {
  // With --log-thumbnails the log has its own (start_source), not the streamed ones.
  if (flight_log_ && !options_.log_thumbnails) flight_log_->thumbnail(bytes);
  if (link_) link_->broadcast_transfer(ContentKind::thumbnail_jpeg, bytes);
}

void Agent::on_command_done(const Command& c, const std::string& outcome) {
  if (!flight_log_) return;
  flight_log_->command(c, outcome);
  if (!outcome.empty()) return;
  // A new or an earlier controller now runs: the log keeps which file flies from here on.
  std::string slot;
  if (c.kind == CommandKind::set_controller) {
    if (auto b = decode_struct<SetController>(c.body)) slot = b->slot;
  } else if (c.kind == CommandKind::rollback_controller) {
    if (auto b = decode_struct<RollbackController>(c.body)) slot = b->slot;
  }
  for (const control::SlotStatus& s : controllers_->status()) {
    if (s.slot != slot) continue;
    flight_log_->controller(s.slot, s.version, control::hex(s.sha256),
                            controllers_->file(s.slot, s.version),
                            c.kind == CommandKind::set_controller ? "installed" : "rolled back to");
  }
}

void Agent::watch_log_and_peers(const AgentHealth& h) {
  RecordingStatus r;
  if (flight_log_) {
    r = flight_log_->status();
  } else {
    r.state = log_problem_.empty() ? 0 : 2;
    r.error = log_problem_;
  }
  if (flight_log_ && r.state == 2 && !warned_log_stopped_) {
    warned_log_stopped_ = true;
    log("warning: " + r.error + "; the flight goes on without a log");
  }
  // The message's bounds: the file's tail, the error's start.
  if (r.file.size() > 200) r.file = "..." + r.file.substr(r.file.size() - 197);
  if (r.error.size() > 200) r.error.resize(200);
  if (link_) link_->broadcast(r);
  if (!flight_log_) return;
  flight_log_->message(r);
  AgentHealth logged = h;
  if (link_) {
    logged.commands_applied = link_->commands_applied();
    logged.link = link_->first_live_peer_counters();
    for (const auto& [who, alive] : link_->peer_liveness()) {
      auto [it, fresh] = peer_alive_.try_emplace(who, alive);
      if (fresh ? alive : it->second != alive) flight_log_->peer(who, alive);
      it->second = alive;
    }
  }
  flight_log_->message(logged);
}

void Agent::set_stop_reason(const std::string& why) {
  std::lock_guard lock(stop_mutex_);
  stop_reason_ = why;
}

}  // namespace vireo::runtime
