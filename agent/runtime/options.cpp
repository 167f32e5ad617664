#include "runtime/options.h"

#include <CLI/CLI.hpp>

#include <sstream>

namespace vireo::runtime {

ParseOutcome parse_agent_options(int argc, const char* const* argv, const std::string& version) {
  AgentOptions o;
  std::string gen_key;
  CLI::App app{"vireo-agent: the onboard vision and control agent of Vireo"};
  app.set_version_flag("--version", "vireo-agent " + version);
  app.add_option("--listen", o.listen, "UDP address to listen on, HOST:PORT")
      ->capture_default_str();
  app.add_option("--gs", o.gs, "ground station to send to before it is heard, HOST:PORT");
  app.add_option("--key", o.key_file, "pre-shared key file (64 hex characters, mode 0600)");
  app.add_flag("--no-link", o.no_link, "run without any link (no key needed)");
  app.add_option("--duration", o.duration_s, "stop after SECONDS (0 = run until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--vehicle-id", o.vehicle_id, "vehicle id sent in every datagram")
      ->check(CLI::Range(1, 65535))
      ->capture_default_str();
  app.add_option("--health-rate", o.health_rate_hz, "agent health telemetry rate, Hz")
      ->check(CLI::Range(1.0, 50.0))
      ->capture_default_str();
  app.add_option("--gen-key", gen_key, "write a new random key to FILE (mode 0600) and exit");

  ParseOutcome out;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    out.text = app.help();
    return out;
  } catch (const CLI::CallForVersion&) {
    out.text = "vireo-agent " + version + "\n";
    return out;
  } catch (const CLI::ParseError& e) {
    out.exit_code = 2;
    out.text = std::string("vireo-agent: ") + e.what() + " (see --help)\n";
    return out;
  }
  if (!gen_key.empty()) {
    o.gen_key = gen_key;
  } else if (!o.no_link && o.key_file.empty()) {
    out.exit_code = 2;
    out.text = "vireo-agent: --key FILE is required (make one with: vireo-agent --gen-key FILE),"
               " or pass --no-link\n";
    return out;
  }
  out.options = o;
  return out;
}

}  // namespace vireo::runtime
