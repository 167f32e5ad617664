// vireo-link: field checks of a running agent's link, and the schema for docs/protocol.md.
#include <CLI/CLI.hpp>

#include <boost/asio/io_context.hpp>

#include <cstdio>
#include <exception>
#include <iostream>

#include "link/link.h"
#include "schema_doc.h"
#include "tools/guarded_main.h"

namespace {

using namespace vireo;
using protocol::MessageType;

struct ProbeOptions {
  std::string agent;
  std::string key_file;
  double seconds = 3;
  double max_loss_pct = 10;
  double max_rtt_ms = 500;
};

int probe(const ProbeOptions& o) {
  auto agent = transport::parse_endpoint(o.agent);
  if (!agent) {
    std::fprintf(stderr, "vireo-link: --agent: %s\n", agent.error().c_str());
    return 2;
  }
  auto key = protocol::load_key_file(o.key_file);
  if (!key) {
    std::fprintf(stderr, "vireo-link: %s\n", key.error().c_str());
    return 2;
  }
  boost::asio::io_context io;
  link::LinkConfig config;
  config.role = protocol::Role::probe;
  config.key = key.value();
  config.fixed_peers = {agent.value()};
  const auto any = agent->address().is_v6() ? boost::asio::ip::address_v6::any().to_string()
                                            : boost::asio::ip::address_v4::any().to_string();
  link::Link link(io, transport::make_udp(io, {boost::asio::ip::make_address(any), 0}), config);
  std::uint64_t health = 0;
  link.on_message = [&](const link::Inbound& in) {
    if (std::holds_alternative<protocol::AgentHealth>(in.message)) ++health;
  };
  link.on_event = [](const std::string& line) { std::printf("  event: %s\n", line.c_str()); };
  link.start();
  std::printf("probing %s for %.1f s\n", o.agent.c_str(), o.seconds);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.seconds);
  auto next_print = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (std::chrono::steady_clock::now() < end) {
    io.run_for(std::chrono::milliseconds(50));
    if (std::chrono::steady_clock::now() >= next_print) {
      next_print += std::chrono::seconds(1);
      const auto p = link.peers().at(0);
      const auto& c = p.stats.counters;
      std::printf("  heartbeat %.0f Hz  health %.0f Hz  rtt %.2f ms  loss %.1f %%  received %llu\n",
                  p.stats.rate_hz[static_cast<int>(MessageType::heartbeat)],
                  p.stats.rate_hz[static_cast<int>(MessageType::agent_health)], c.rtt_ms,
                  c.loss_pct, static_cast<unsigned long long>(c.received));
    }
  }
  const auto p = link.peers().at(0);
  const auto& c = p.stats.counters;
  link.stop();
  std::printf(
      "agent %s: session %u, vehicle %u, received %llu (health %llu), lost %llu, "
      "rejected %llu, rtt %.2f ms, loss %.1f %%\n",
      o.agent.c_str(), p.session_id, p.vehicle_id, static_cast<unsigned long long>(c.received),
      static_cast<unsigned long long>(health), static_cast<unsigned long long>(c.lost),
      static_cast<unsigned long long>(c.rejected), c.rtt_ms, c.loss_pct);
  std::string problem;
  if (!p.heard) {
    problem = "no authenticated datagram from the agent (not running, wrong address, or wrong key)";
    if (c.rejected_by_reason.size()) problem += "; rejected datagrams came back: wrong key?";
  } else if (!p.confirmed) {
    problem = "the agent does not hear this probe";
  } else if (c.rtt_ms < 0) {
    problem = "no round-trip time measured";
  } else if (c.loss_pct > o.max_loss_pct) {
    problem = "loss above " + std::to_string(o.max_loss_pct) + " %";
  } else if (c.rtt_ms > o.max_rtt_ms) {
    problem = "round-trip time above " + std::to_string(o.max_rtt_ms) + " ms";
  }
  if (!problem.empty()) {
    std::printf("UNHEALTHY: %s\n", problem.c_str());
    return 1;
  }
  std::printf("HEALTHY\n");
  return 0;
}

}  // namespace

static int run(int argc, char** argv) {
  CLI::App app{"vireo-link: check a running agent's link, print the protocol schema"};
  app.set_version_flag("--version", std::string("vireo-link ") + VIREO_VERSION);
  app.require_subcommand(1);
  ProbeOptions o;
  auto* probe_cmd = app.add_subcommand("probe",
                                       "talk to an agent like a ground station; exit 0 "
                                       "when the link is healthy");
  probe_cmd->add_option("--agent", o.agent, "agent address HOST:PORT")->required();
  probe_cmd->add_option("--key", o.key_file, "pre-shared key file")->required();
  probe_cmd->add_option("--seconds", o.seconds, "how long to probe")
      ->check(CLI::Range(0.5, 3600.0))
      ->capture_default_str();
  probe_cmd->add_option("--max-loss", o.max_loss_pct, "loss % above which the link is unhealthy")
      ->capture_default_str();
  probe_cmd->add_option("--max-rtt", o.max_rtt_ms, "RTT in ms above which the link is unhealthy")
      ->capture_default_str();
  auto* schema_cmd = app.add_subcommand("schema", "print every message and field as Markdown");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::CallForVersion&) {
    std::cout << "vireo-link " << VIREO_VERSION << "\n";
    return 0;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) {  // help of a subcommand
      app.exit(e);
      return 0;
    }
    std::fprintf(stderr, "vireo-link: %s (see --help)\n", e.what());
    return 2;
  }
  if (schema_cmd->parsed()) {
    std::cout << tools::schema_markdown();
    return 0;
  }
  return probe(o);
}

int main(int argc, char** argv) {
  return vireo::tools::guarded_main("vireo-link", run, argc, argv);
}
