#include "app/options.h"

#include <CLI/CLI.hpp>

#include "protocol/auth.h"
#include "transport/transport.h"

namespace vireo::gsapp {

OptionsOutcome parse_groundstation_options(int argc, const char* const* argv,
                                           const std::string& version) {
  GroundStationOptions o;
  CLI::App app{
      "vireo-groundstation: the Vireo operator console.\n"
      "With --agent and --key it connects at start; otherwise it uses the last connection\n"
      "(remembered) or opens Link > Connect..."};
  app.set_version_flag("--version", "vireo-groundstation " + version);
  app.add_option("--agent", o.agent, "the agent's UDP address, HOST:PORT (vireo-agent --listen)");
  app.add_option("--key", o.key_file, "pre-shared key file (64 hex characters, mode 0600)");
  app.add_option("--panel", o.panel, "the panel to show at start")
      ->check(CLI::IsMember({"charts", "attitude", "stereo", "tracking", "tuner"}));
  app.add_option("--camera", o.camera,
                 "the camera to watch (cam_omni, cam_left, cam_right, cam_track); asked for "
                 "once the agent lists it");
  auto* no_record = app.add_flag("--no-record", o.no_record,
                                 "do not record this session (default: record into a dated file)");
  app.add_option("--record-dir", o.record_dir,
                 "where the dated recordings go (default: as chosen in Recording > Choose "
                 "folder, else $VIREO_LOG_DIR, else ~/.local/state/vireo/logs)")
      ->excludes(no_record);
  auto* shot = app.add_option("--screenshot", o.screenshot_file,
                              "save the window as this PNG after --screenshot-after seconds, "
                              "then quit (for docs; run under xvfb-run without a display)");
  app.add_option("--screenshot-after", o.screenshot_after_s, "seconds before --screenshot")
      ->check(CLI::Range(0.0, 3600.0))
      ->needs(shot)
      ->capture_default_str();

  OptionsOutcome out;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    out.text = app.help();
    return out;
  } catch (const CLI::CallForVersion&) {
    out.text = "vireo-groundstation " + version + "\n";
    return out;
  } catch (const CLI::ParseError& e) {
    out.exit_code = 2;
    out.text = std::string("vireo-groundstation: ") + e.what() + " (see --help)\n";
    return out;
  }
  if (!o.agent.empty()) {
    auto agent = transport::parse_endpoint(o.agent);
    if (!agent) {
      out.exit_code = 2;
      out.text = "vireo-groundstation: --agent: " + agent.error() + "\n";
      return out;
    }
    if (agent->port() == 0) {
      out.exit_code = 2;
      out.text = "vireo-groundstation: --agent: address '" + o.agent +
                 "': port 0 is not an agent's port\n";
      return out;
    }
  }
  if (!o.key_file.empty()) {
    auto key = protocol::load_key_file(o.key_file);
    if (!key) {
      out.exit_code = 2;
      out.text = "vireo-groundstation: --key: " + key.error() + "\n";
      return out;
    }
  }
  out.options = o;
  return out;
}

}  // namespace vireo::gsapp
