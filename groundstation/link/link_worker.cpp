#include "link/link_worker.h"

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>

#include <QCryptographicHash>
#include <QMetaObject>

#include <chrono>
#include <exception>
#include <map>
#include <optional>
#include <thread>
#include <utility>

#include "link/command_text.h"
#include "link/metatypes.h"
#include "protocol/codec.h"

namespace vireo::gslink {

namespace {
/// An agent not heard this long after connecting gets one hint in the event log.
constexpr std::int64_t kSilentHintMs = 3000;
/// Dropped thumbnails are logged at most this often.
constexpr std::int64_t kDropLinePeriodMs = 2000;
}  // namespace

struct LinkWorker::Io {
  boost::asio::io_context context;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work{
      context.get_executor()};
  std::unique_ptr<Session> session;  ///< touched on the io thread only
  std::thread thread;
};

/// One run of the link, from connectTo to the next connectTo or disconnect. Io thread only.
struct LinkWorker::Session {
  Session(boost::asio::io_context& io, std::uint64_t generation_in)
      : timer(io), generation(generation_in) {}
  std::unique_ptr<link::Link> link;
  boost::asio::steady_timer timer;
  std::uint64_t generation;
  transport::Endpoint agent;
  QString agent_text;
  std::int64_t started_ns = 0;
  bool hinted_silence = false;
  std::map<std::uint32_t, QString> descriptions;  ///< in-flight commands by id
};

LinkWorker::LinkWorker(QObject* parent) : QObject(parent), io_(std::make_unique<Io>()) {
  register_link_metatypes();
  io_->thread = std::thread([this] {
    // A handler that throws must not take the process down with std::terminate: report, go on.
    for (;;) {
      try {
        io_->context.run();
        return;
      } catch (const std::exception& e) {
        const QString what = QString::fromUtf8(e.what());
        QMetaObject::invokeMethod(
            this, [this, what] { emit eventLine("link error: " + what); }, Qt::QueuedConnection);
      }
    }
  });
}

LinkWorker::~LinkWorker() {
  ++generation_;  // nothing queued from here on reaches a slot
  boost::asio::post(io_->context, [this] { stop_session(); });
  io_->work.reset();
  io_->thread.join();
}

template <class F>
void LinkWorker::to_gui(std::uint64_t generation, F f) {
  QMetaObject::invokeMethod(
      this,
      [this, generation, f = std::move(f)] {
        if (generation == generation_) f();
      },
      Qt::QueuedConnection);
}

QString LinkWorker::connectTo(const QString& agent_text, const QString& key_file) {
  auto target = resolve_target(agent_text, key_file);
  if (!target) return target.error();
  connectTo(target.value());
  return {};
}

void LinkWorker::connectTo(const LinkTarget& target) {
  const std::uint64_t generation = ++generation_;
  running_ = true;
  agent_text_ = target.agent_text;
  boost::asio::post(io_->context, [this, target, generation] {
    stop_session();
    start_session(target, generation);
  });
}

void LinkWorker::disconnectFromAgent() {
  ++generation_;
  boost::asio::post(io_->context, [this] { stop_session(); });
  if (running_) emit eventLine("disconnected from " + agent_text_);
  running_ = false;
  agent_text_.clear();
}

void LinkWorker::sendCommand(protocol::CommandKind kind, std::vector<std::uint8_t> body,
                             const QString& description) {
  const std::uint64_t generation = generation_;
  boost::asio::post(io_->context, [this, kind, body = std::move(body), description, generation] {
    submit_command(kind, body, description, generation);
  });
}

void LinkWorker::submit_command(protocol::CommandKind kind, const std::vector<std::uint8_t>& body,
                                const QString& description, std::uint64_t generation) {
  {
    CommandReport report;
    report.kind = kind;
    report.description = description;
    Session* s = io_->session.get();
    if (!s || s->generation != generation) {
      report.reason = QStringLiteral("not connected to an agent");
      // Addressed to the generation the operator saw; dropped if that is gone already.
      to_gui(generation, [this, report] { emit commandReport(report); });
      return;
    }
    const auto id = s->link->send_command(kind, body);
    if (!id) {
      report.reason = QStringLiteral("the agent has not been heard yet");
    } else {
      report.status = CommandReport::Status::sent;
      report.command_id = *id;
      report.attempts = 1;
      s->descriptions[*id] = description;
    }
    to_gui(generation, [this, report] { emit commandReport(report); });
  }
}

void LinkWorker::sendController(const QByteArray& file, protocol::SetController params,
                                const QString& description) {
  const std::uint64_t generation = generation_;
  const QByteArray digest = QCryptographicHash::hash(file, QCryptographicHash::Sha256);
  params.sha256.assign(digest.begin(), digest.end());
  boost::asio::post(io_->context, [this, file, params, description, generation]() mutable {
    Session* s = io_->session.get();
    if (s && s->generation == generation) {
      params.transfer_id = s->link->broadcast_transfer(
          protocol::ContentKind::controller_json,
          std::span(reinterpret_cast<const std::uint8_t*>(file.constData()),
                    static_cast<std::size_t>(file.size())));
    }
    // The command follows the transfer's chunks on the same socket; a lost chunk shows as the
    // agent's "no controller file with sha256 ... received".
    submit_command(protocol::CommandKind::set_controller, protocol::encode_struct(params),
                   description, generation);
  });
}

void LinkWorker::resetStats() {
  boost::asio::post(io_->context, [this] {
    if (io_->session) io_->session->link->reset_stats();
  });
}

void LinkWorker::report_dropped_thumbnail(std::uint32_t transfer_id, const QString& reason) {
  ++thumbnails_dropped_;
  // One line at first, then at most one per kDropLinePeriodMs: a corrupt stream must not flood
  // the log at the thumbnail rate.
  const std::int64_t now_ns = link::steady_now_ns();
  if (thumbnails_dropped_ == 1 || now_ns - last_drop_line_ns_ >= kDropLinePeriodMs * 1'000'000) {
    last_drop_line_ns_ = now_ns;
    emit eventLine(QStringLiteral("thumbnail transfer %1 dropped: %2 (%3 dropped so far)")
                       .arg(transfer_id)
                       .arg(reason)
                       .arg(thumbnails_dropped_));
  }
  emit thumbnailDropped(reason);
}

void LinkWorker::receive_controller_file(const protocol::Transfer& transfer,
                                         std::uint64_t generation) {
  auto file = protocol::decode_controller_file(transfer.data);
  QString problem;
  if (!file) {
    problem = QString::fromStdString(file.error());
  } else {
    const QByteArray digest =
        QCryptographicHash::hash(QByteArray::fromStdString(file->text), QCryptographicHash::Sha256);
    if (!std::equal(digest.begin(), digest.end(), file->info.sha256.begin(),
                    file->info.sha256.end(),
                    [](char a, std::uint8_t b) { return static_cast<std::uint8_t>(a) == b; })) {
      problem = QStringLiteral("controller_file: the SHA-256 of %1 v%2 does not match its file")
                    .arg(QString::fromStdString(file->info.slot))
                    .arg(file->info.version);
    }
  }
  if (!problem.isEmpty()) {
    const QString line = QStringLiteral("controller file transfer %1 dropped: %2")
                             .arg(transfer.transfer_id)
                             .arg(problem);
    to_gui(generation, [this, line] { emit eventLine(line); });
    return;
  }
  to_gui(generation, [this, f = std::move(*file)] { emit controllerFileReceived(f); });
}

void LinkWorker::start_session(const LinkTarget& target, std::uint64_t generation) {
  link::LinkConfig config;
  config.role = protocol::Role::ground_station;
  config.key = target.key;
  config.fixed_peers = {target.agent};
  config.accept_new_peers = false;
  const transport::Endpoint local(
      target.agent.address().is_v6() ? boost::asio::ip::udp::v6() : boost::asio::ip::udp::v4(), 0);
  std::unique_ptr<transport::Transport> udp;
  try {
    udp = transport::make_udp(io_->context, local);
  } catch (const std::exception& e) {
    const QString reason = "cannot open a UDP socket: " + QString::fromUtf8(e.what());
    to_gui(generation, [this, reason] {
      running_ = false;
      agent_text_.clear();
      emit eventLine(reason);
      emit linkFailed(reason);
    });
    return;
  }

  auto s = std::make_unique<Session>(io_->context, generation);
  s->agent = target.agent;
  s->agent_text = target.agent_text;
  s->started_ns = link::steady_now_ns();
  s->link = std::make_unique<link::Link>(io_->context, std::move(udp), config);
  Session* raw = s.get();
  s->link->on_event = [this, generation](const std::string& line) {
    const QString text = QString::fromStdString(line);
    to_gui(generation, [this, text] { emit eventLine(text); });
  };
  s->link->on_message = [this, generation, raw](const link::Inbound& in) {
    if (in.from != raw->agent) return;
    if (const auto* health = std::get_if<protocol::AgentHealth>(&in.message)) {
      to_gui(generation, [this, h = *health] { emit healthReceived(h); });
    } else if (const auto* state = std::get_if<protocol::VehicleState>(&in.message)) {
      to_gui(generation, [this, v = *state] { emit vehicleStateReceived(v); });
    } else if (const auto* att = std::get_if<protocol::AttitudeEstimate>(&in.message)) {
      to_gui(generation, [this, a = *att] { emit attitudeEstimateReceived(a); });
    } else if (const auto* st = std::get_if<protocol::StereoEstimate>(&in.message)) {
      to_gui(generation, [this, e = *st] { emit stereoEstimateReceived(e); });
    } else if (const auto* tr = std::get_if<protocol::TrackingState>(&in.message)) {
      to_gui(generation, [this, t = *tr] { emit trackingStateReceived(t); });
    } else if (const auto* rs = std::get_if<protocol::RecordingStatus>(&in.message)) {
      to_gui(generation, [this, r = *rs] { emit recordingStatusReceived(r); });
    } else if (const auto* ps = std::get_if<protocol::ProbationStatus>(&in.message)) {
      to_gui(generation, [this, p = *ps] { emit probationStatusReceived(p); });
    }
  };
  s->link->on_transfer = [this, generation, raw](const link::Endpoint& from,
                                                 protocol::Transfer transfer) {
    if (from != raw->agent) return;
    if (transfer.content == protocol::ContentKind::controller_file) {
      receive_controller_file(transfer, generation);
      return;
    }
    if (transfer.content != protocol::ContentKind::thumbnail_jpeg) return;
    const std::int64_t arrived_ns = link::steady_now_ns();  // before decoding: age counts it
    // Decoded here, off the GUI thread; a bad one is counted and reported, never shown.
    auto decoded = decode_thumbnail_frame(transfer.data);
    if (!decoded) {
      const QString reason = decoded.error();
      const std::uint32_t id = transfer.transfer_id;
      to_gui(generation, [this, reason, id] { report_dropped_thumbnail(id, reason); });
      return;
    }
    ThumbnailFrame frame = std::move(decoded.value());
    frame.arrived_ns = arrived_ns;
    frame.transfer_id = transfer.transfer_id;
    for (const link::PeerStatus& p : raw->link->peers()) {
      if (p.endpoint == raw->agent) frame.rtt_ms = p.stats.counters.rtt_ms;
    }
    to_gui(generation, [this, frame = std::move(frame)] { emit thumbnailReceived(frame); });
  };
  s->link->on_command_outcome = [this, generation, raw](const protocol::CommandOutcome& o) {
    CommandReport report;
    report.command_id = o.command_id;
    report.kind = o.kind;
    report.reason = QString::fromStdString(o.reason);
    report.attempts = o.attempts;
    using Status = protocol::CommandOutcome::Status;
    report.status = o.status == Status::applied    ? CommandReport::Status::applied
                    : o.status == Status::rejected ? CommandReport::Status::rejected
                                                   : CommandReport::Status::timed_out;
    if (auto it = raw->descriptions.find(o.command_id); it != raw->descriptions.end()) {
      report.description = it->second;
      raw->descriptions.erase(it);
    }
    to_gui(generation, [this, report] { emit commandReport(report); });
  };
  s->link->start();
  const QString line = QStringLiteral("connecting to %1 (local UDP port %2, session %3)")
                           .arg(target.agent_text)
                           .arg(s->link->local_endpoint().port())
                           .arg(s->link->session_id());
  to_gui(generation, [this, line] { emit eventLine(line); });
  io_->session = std::move(s);
  take_snapshot();
  schedule_snapshot();
}

void LinkWorker::stop_session() {
  if (!io_->session) return;
  std::unique_ptr<Session> s = std::move(io_->session);
  s->timer.cancel();
  s->link->stop();
  // Destroyed after the completions already queued for its socket and timers have run.
  boost::asio::post(io_->context, [s = std::move(s)] {});
}

void LinkWorker::schedule_snapshot() {
  Session* s = io_->session.get();
  s->timer.expires_after(std::chrono::milliseconds(kSnapshotPeriodMs));
  s->timer.async_wait([this, generation = s->generation](const boost::system::error_code& error) {
    if (error || !io_->session || io_->session->generation != generation) return;
    take_snapshot();
    schedule_snapshot();
  });
}

void LinkWorker::take_snapshot() {
  Session& s = *io_->session;
  LinkSnapshot snap;
  snap.agent_text = s.agent_text;
  snap.running_for_ms = (link::steady_now_ns() - s.started_ns) / 1'000'000;
  snap.local_port = s.link->local_endpoint().port();
  snap.own_session_id = s.link->session_id();
  for (link::PeerStatus& p : s.link->peers()) {
    if (p.endpoint == s.agent) snap.agent = std::move(p);
  }
  snap.agent.endpoint = s.agent;
  snap.unknown_sources = s.link->unknown_sources();
  snap.transport = s.link->transport_stats();
  if (!snap.agent.heard && !s.hinted_silence && snap.running_for_ms > kSilentHintMs) {
    s.hinted_silence = true;
    const QString hint = QStringLiteral(
                             "no answer from %1 yet: is the agent running there, with the same "
                             "key?")
                             .arg(s.agent_text);
    to_gui(s.generation, [this, hint] { emit eventLine(hint); });
  }
  to_gui(s.generation, [this, snap = std::move(snap)] { emit snapshotReady(snap); });
}

}  // namespace vireo::gslink
