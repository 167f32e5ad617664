#include "runtime/agent_link.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "protocol/codec.h"
#include "protocol/controller_file.h"

namespace vireo::runtime {

using namespace vireo::protocol;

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

AgentLink::AgentLink(Targets targets, Log log) : targets_(targets), log_(std::move(log)) {}

AgentLink::~AgentLink() = default;

base::Result<std::unique_ptr<AgentLink>, int> AgentLink::open(boost::asio::io_context& io,
                                                              const AgentOptions& options,
                                                              const Key& key, Targets targets,
                                                              Log log) {
  auto listen = transport::parse_endpoint(options.listen);
  if (!listen) {
    log("vireo-agent: --listen: " + listen.error());
    return 2;
  }
  link::LinkConfig config;
  config.role = Role::agent;
  config.vehicle_id = static_cast<std::uint16_t>(options.vehicle_id);
  config.key = key;
  config.accept_new_peers = true;
  for (const std::string& gs : options.gs) {
    auto e = transport::parse_endpoint(gs);
    if (!e) {
      log("vireo-agent: --gs: " + e.error());
      return 2;
    }
    config.fixed_peers.push_back(e.value());
  }
  std::unique_ptr<transport::Transport> udp;
  try {
    udp = transport::make_udp(io, listen.value());
  } catch (const std::exception& e) {
    log("vireo-agent: cannot listen on " + options.listen + ": " + e.what());
    return 1;
  }
  std::unique_ptr<AgentLink> self(new AgentLink(targets, std::move(log)));
  AgentLink* a = self.get();
  a->link_ = std::make_unique<link::Link>(io, std::move(udp), config);
  a->link_->on_event = [a](const std::string& line) { a->log_(line); };
  a->link_->on_command = [a](const link::Endpoint& from, const Command& c) {
    a->requester_ = from;
    return a->apply(c);
  };
  a->link_->on_transfer = [a](const link::Endpoint&, Transfer t) { a->keep_transfer(t); };
  a->link_->start();
  const auto local = a->link_->local_endpoint();
  a->log_("listening on " + local.address().to_string() + ":" + std::to_string(local.port()) +
          ", vehicle " + std::to_string(options.vehicle_id) + ", session " +
          std::to_string(a->link_->session_id()));
  return self;
}

void AgentLink::broadcast(const Message& m) {
  link_->broadcast(m);
}

void AgentLink::broadcast_transfer(ContentKind content, const std::vector<std::uint8_t>& data) {
  link_->broadcast_transfer(content, data);
}

void AgentLink::send_health(AgentHealth h) {
  h.commands_applied = commands_applied_;
  for (const auto& p : link_->peers()) {
    if (!p.alive) continue;
    h.link = p.stats.counters;
    link_->send(p.endpoint, h);
  }
}

void AgentLink::stop() {
  link_->stop();
}

void AgentLink::log_summary() const {
  for (const auto& p : link_->peers()) {
    const auto& c = p.stats.counters;
    log_(std::string("peer ") + to_string(p.role) + " " + p.endpoint.address().to_string() + ":" +
         std::to_string(p.endpoint.port()) + ": received " + std::to_string(c.received) +
         ", lost " + std::to_string(c.lost) + ", duplicated " + std::to_string(c.duplicated) +
         ", rejected " + std::to_string(c.rejected) + by_reason(c));
  }
  const auto u = link_->unknown_sources().counters;
  log_("unknown sources: rejected " + std::to_string(u.rejected) + ", duplicated " +
       std::to_string(u.duplicated) + by_reason(u));
  const auto t = link_->transport_stats();
  log_("socket: received " + std::to_string(t.received) + " datagrams (oversized " +
       std::to_string(t.oversized) + "), sent " + std::to_string(t.sent) + " (failed " +
       std::to_string(t.send_failed) + ")");
}

std::vector<std::pair<std::string, bool>> AgentLink::peer_liveness() const {
  std::vector<std::pair<std::string, bool>> out;
  for (const auto& p : link_->peers()) {
    out.emplace_back(std::string(to_string(p.role)) + " " + p.endpoint.address().to_string() + ":" +
                         std::to_string(p.endpoint.port()),
                     p.alive);
  }
  return out;
}

LinkCounters AgentLink::first_live_peer_counters() const {
  for (const auto& p : link_->peers()) {
    if (p.alive) return p.stats.counters;
  }
  return {};
}

std::string AgentLink::apply(const Command& c) {
  std::string outcome = apply_one(c);
  if (on_command_done) on_command_done(c, outcome);
  return outcome;
}

std::string AgentLink::apply_one(const Command& c) {
  switch (c.kind) {
    case CommandKind::set_health_rate: {
      auto body = decode_struct<SetHealthRate>(c.body);
      if (!body) return "set_health_rate: malformed body";
      const float rate = body->rate_hz;
      if (!std::isfinite(rate) || rate < 1 || rate > 50) {
        return "set_health_rate: rate_hz " + std::to_string(rate) + " outside 1..50";
      }
      targets_.publisher.set_health_rate(rate);
      break;
    }
    case CommandKind::reset_link_stats:
      if (!c.body.empty()) return "reset_link_stats: takes no body";
      link_->reset_stats();
      break;
    case CommandKind::select_template: {
      auto body = decode_struct<SelectTemplate>(c.body);
      if (!body) return "select_template: malformed body";
      auto t = targets_.loops.tracking();
      if (!t) return "select_template: the source has no tracking camera";
      if (std::string why = t->select(*body); !why.empty()) return why;
      break;
    }
    case CommandKind::release_template: {
      if (!c.body.empty()) return "release_template: takes no body";
      auto t = targets_.loops.tracking();
      if (!t) return "release_template: the source has no tracking camera";
      if (std::string why = t->release(); !why.empty()) return why;
      break;
    }
    case CommandKind::set_heading_control: {
      auto body = decode_struct<SetHeadingControl>(c.body);
      if (!body || body->enabled > 1) return "set_heading_control: malformed body";
      auto t = targets_.loops.tracking();
      if (!t) return "set_heading_control: the source has no tracking camera";
      t->set_heading_control(body->enabled == 1);
      break;
    }
    case CommandKind::set_thumbnails: {
      auto body = decode_struct<SetThumbnails>(c.body);
      if (!body) return "set_thumbnails: malformed body";
      if (std::string why = targets_.telemetry.set_thumbnails(*body); !why.empty()) return why;
      log_("thumbnails: " + body->camera + ", " + std::to_string(body->max_width) +
           " px, quality " + std::to_string(body->quality) + ", " + std::to_string(body->rate_hz) +
           " Hz");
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
      if (std::string why = rollback_controller(*body); !why.empty()) return why;
      break;
    }
    case CommandKind::get_controller: {
      auto body = decode_struct<GetController>(c.body);
      if (!body) return "get_controller: malformed body";
      if (std::string why = get_controller(*body); !why.empty()) return why;
      break;
    }
  }
  // A query changes nothing: the count is of commands that acted.
  if (c.kind != CommandKind::get_controller) ++commands_applied_;
  log_("applied command " + std::to_string(c.command_id) + " (" + to_string(c.kind) + ")");
  return {};
}

std::string AgentLink::apply_controller(const SetController& c) {
  if (c.sha256.size() != 32) {
    return "set_controller: sha256 has " + std::to_string(c.sha256.size()) + " bytes, not 32";
  }
  if (auto bad = ProbationWatch::check(c)) return *bad;
  control::Sha256 want;
  std::copy(c.sha256.begin(), c.sha256.end(), want.begin());
  auto file = std::find_if(received_files_.rbegin(), received_files_.rend(),
                           [&](const ReceivedFile& f) { return f.sha256 == want; });
  if (file == received_files_.rend()) {
    return "set_controller: no controller file with sha256 " + control::hex(want, 4) +
           "... received (transfer " + std::to_string(c.transfer_id) + " lost? send it again)";
  }
  std::uint64_t running = 0;
  for (const control::SlotStatus& s : targets_.controllers.status()) {
    if (s.slot == c.slot) running = s.version;
  }
  const std::uint64_t fallback = targets_.probation.fallback_for(c.slot, running);
  auto version = targets_.controllers.install(c.slot, file->text);
  if (!version) {
    log_("controller " + c.slot + ": rejected (sha256 " + control::hex(want, 4) +
         "): " + version.error());
    return "set_controller: " + version.error();
  }
  log_("controller " + c.slot + ": version " + std::to_string(*version) + " installed (sha256 " +
       control::hex(want, 4) + ")");
  targets_.probation.start(c.slot, *version, fallback, ProbationWatch::limits_of(c),
                           link::steady_now_ns());
  return {};
}

std::string AgentLink::rollback_controller(const RollbackController& c) {
  auto running = targets_.controllers.rollback(c.slot, c.version);
  if (!running) {
    log_("controller " + c.slot + ": rollback to version " + std::to_string(c.version) +
         " rejected: " + running.error());
    return "rollback_controller: " + running.error();
  }
  log_("controller " + c.slot + ": rolled back to version " + std::to_string(*running));
  targets_.probation.operator_rollback(c.slot, link::steady_now_ns());
  return {};
}

std::string AgentLink::get_controller(const GetController& c) {
  std::uint64_t running = 0;
  std::string held;
  std::vector<std::uint64_t> history;
  for (const control::SlotStatus& s : targets_.controllers.status()) {
    if (s.slot != c.slot) continue;
    running = s.version;
    history = s.history;
    for (std::uint64_t v : s.history) held += (held.empty() ? "" : ", ") + std::to_string(v);
  }
  if (running == 0) return "get_controller: unknown slot '" + c.slot + "' (pan, tilt or heading)";
  const std::uint64_t version = c.version == 0 ? running : c.version;
  auto text = targets_.controllers.file(c.slot, version);
  if (!text) {
    return "get_controller: " + c.slot + " holds no version " + std::to_string(version) +
           " (holds " + held + ")";
  }
  ControllerFileInfo info;
  info.slot = c.slot;
  info.version = version;
  info.running = version == running ? 1 : 0;
  for (std::uint64_t v : history) info.held.push_back({v});
  const control::Sha256 digest = control::sha256(*text);
  info.sha256.assign(digest.begin(), digest.end());
  link_->send_transfer(requester_, ContentKind::controller_file,
                       encode_controller_file(std::move(info), *text));
  return {};
}

void AgentLink::keep_transfer(const Transfer& t) {
  // Only controller files are taken from a ground station, at most 256 KiB, the last 4.
  if (t.content != ContentKind::controller_json || t.data.size() > 256 * 1024) return;
  ReceivedFile f;
  f.text.assign(t.data.begin(), t.data.end());
  f.sha256 = control::sha256(f.text);
  f.transfer_id = t.transfer_id;
  received_files_.push_back(std::move(f));
  if (received_files_.size() > 4) received_files_.erase(received_files_.begin());
}

}  // namespace vireo::runtime
