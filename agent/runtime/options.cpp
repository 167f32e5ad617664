#include "runtime/options.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <limits>
#include <sstream>

#include "io/sources.h"
#include "text/number.h"
#include "transport/transport.h"

namespace vireo::runtime {
namespace {

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// CLI11's Range accepts "nan" (every comparison with NaN is false) and prints bounds as
// 1.000000; these say what is wrong in the user's terms and reject non-finite values.
CLI::Validator finite_in(double lo, double hi) {
  const std::string range = number_text(lo) + ".." + number_text(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        const auto v = vireo::text::parse_double(text);
        if (!v) return v.error();
        if (*v < lo || *v > hi) return "'" + text + "' is outside " + range;
        return {};
      },
      range);
}

CLI::Validator integer_in(long lo, long hi) {
  const std::string range = std::to_string(lo) + ".." + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        const auto v = vireo::text::parse_int64(text);
        if (!v) return v.error();
        if (*v < lo || *v > hi) return "'" + text + "' is outside " + range;
        return {};
      },
      range);
}

// HOST:PORT, checked when the command line is read rather than after the key file is loaded.
CLI::Validator endpoint() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        auto e = transport::parse_endpoint(text);
        return e ? std::string() : e.error();
      },
      "HOST:PORT");
}

// --source: the forms io::parse_source_spec reads, and "none".
CLI::Validator source_spec() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text == "none") return {};
        auto s = io::parse_source_spec(text);
        return s ? std::string() : s.error();
      },
      "SOURCE");
}

}  // namespace

base::Result<ScriptedSelect, std::string> parse_select(const std::string& text) {
  ScriptedSelect s;
  const auto colon = text.find(':');
  const auto at = text.rfind('@');
  const std::string form = "'" + text + "' is not CAMERA:X,Y,W,H@SECONDS";
  if (colon == std::string::npos || colon == 0 || at == std::string::npos || at < colon) {
    return form;
  }
  s.camera = text.substr(0, colon);
  const auto numbers = vireo::text::parse_doubles(text.substr(colon + 1, at - colon - 1) + "," +
                                                  text.substr(at + 1));
  if (!numbers || numbers->size() != 5) return form;
  const std::vector<double>& v = *numbers;
  s.x_px = v[0];
  s.y_px = v[1];
  s.width_px = v[2];
  s.height_px = v[3];
  s.at_s = v[4];
  if (s.width_px <= 0 || s.height_px <= 0) return "'" + text + "': W and H must be positive";
  if (s.at_s < 0) return "'" + text + "': SECONDS must be >= 0";
  return s;
}

base::Result<LogThumbnails, std::string> parse_log_thumbnails(const std::string& text) {
  const std::vector<std::string_view> parts = vireo::text::split_list(text, ':');
  const std::string quoted = "'" + text + "'";
  if (parts.size() > 3) return quoted + " is not RATE_HZ[:WIDTH_PX[:QUALITY]]";
  LogThumbnails t;
  const auto rate = vireo::text::parse_double(parts[0]);
  if (!rate) return quoted + ": RATE_HZ " + rate.error();
  if (*rate < 0 || *rate > 30) {
    return quoted + ": RATE_HZ '" + std::string(parts[0]) + "' is outside 0..30";
  }
  t.rate_hz = *rate;
  if (parts.size() > 1) {
    const auto width = vireo::text::parse_int(parts[1], 16, 4096);
    if (!width) return quoted + ": WIDTH_PX " + width.error();
    t.max_width = *width;
  }
  if (parts.size() > 2) {
    const auto quality = vireo::text::parse_int(parts[2], 1, 100);
    if (!quality) return quoted + ": QUALITY " + quality.error();
    t.quality = *quality;
  }
  return t;
}

std::string describe(const std::optional<LogThumbnails>& t) {
  if (!t) return "as streamed";
  if (t->rate_hz == 0) return "none";
  return number_text(t->rate_hz) + " Hz, " + std::to_string(t->max_width) + " px, quality " +
         std::to_string(t->quality);
}

namespace {

// The command line as CLI11 fills it in, before its options are checked against each other.
struct CommandLine {
  AgentOptions o;
  std::string gen_key;
  std::string speed = "realtime";
  std::uint64_t seed = 0;
  std::string record;
  std::string estimates;
  std::string select;
  std::string log;
  std::string log_thumbnails;
  CLI::Option* scenario = nullptr;
  CLI::Option* seed_opt = nullptr;
};

// The process and its link, --listen to --gen-key (in --help's order).
void add_process_options(CLI::App& app, CommandLine& c) {
  AgentOptions& o = c.o;
  app.add_option("--listen", o.listen, "UDP address to listen on, HOST:PORT")
      ->check(endpoint())
      ->capture_default_str();
  app.add_option("--gs", o.gs, "ground station to send to before it is heard, HOST:PORT")
      ->check(endpoint());
  app.add_option("--key", o.key_file, "pre-shared key file (64 hex characters, mode 0600)");
  app.add_flag("--no-link", o.no_link, "run without any link (no key needed)");
  app.add_option("--duration", o.duration_s, "stop after SECONDS (0 = run until SIGINT/SIGTERM)")
      ->check(finite_in(0, 1e9));
  app.add_option("--vehicle-id", o.vehicle_id, "vehicle id sent in every datagram")
      ->check(integer_in(1, 65535))
      ->capture_default_str();
  app.add_option("--health-rate", o.health_rate_hz, "agent health telemetry rate, Hz")
      ->check(finite_in(1, 50))
      ->capture_default_str();
  app.add_option("--gen-key", c.gen_key, "write a new random key to FILE (mode 0600) and exit");
}

// Frames, loops and what they write, --source to --progress (in --help's order).
void add_source_options(CLI::App& app, CommandLine& c) {
  AgentOptions& o = c.o;
  app.add_option("--source", o.source,
                 "where frames come from: sim, dataset:DIR, v4l2:/dev/videoN, video:FILE, or none "
                 "(link only, no cameras)")
      ->check(source_spec())
      ->capture_default_str();
  c.scenario = app.add_option("--scenario", o.scenario,
                              "--source sim: scenario NAME (resources/scenarios) or FILE.yaml")
                   ->capture_default_str();
  app.add_option("--scenarios-dir", o.scenarios_dir, "where --scenario NAME is looked up");
  app.add_option("--speed", c.speed,
                 "realtime (paced to the stamps) or max (as fast as possible, lock-step)")
      ->check(CLI::IsMember({"realtime", "max"}))
      ->capture_default_str();
  c.seed_opt =
      app.add_option("--seed", c.seed, "--source sim: random seed (default: the scenario's)")
          ->check(integer_in(0, std::numeric_limits<long>::max()));
  app.add_option("--record-dataset", c.record,
                 "write every frame and state to DIR in the ASL/EuRoC layout (docs/datasets.md)");
  app.add_option("--controllers", o.controllers_dir,
                 "the servoing controllers pan.json, tilt.json, heading.json (docs/fuzzy.md) "
                 "(default: the build's resources/controllers)");
  app.add_option("--state-rate", o.state_rate_hz, "VehicleState messages per second")
      ->check(finite_in(1, 100))
      ->capture_default_str();
  app.add_option("--estimates", c.estimates,
                 "write attitude.csv, stereo.csv, tracking.csv (one row per frame) into DIR");
  app.add_option("--select", c.select,
                 "select a template: CAMERA:X,Y,W,H@SECONDS (full-resolution pixels of the frame "
                 "SECONDS after the first)")
      ->check([](const std::string& text) {
        auto s = parse_select(text);
        return s ? std::string() : s.error();
      });
  app.add_flag("--heading-control", o.heading_control,
               "start with heading control on: the heading controller turns the vehicle towards "
               "the target (the operator's switch; set_heading_control changes it)");
  auto* log = app.add_option("--log", c.log,
                             "the flight log, an MCAP file (docs/log-format.md); never "
                             "overwritten (default: a dated file in --log-dir)");
  app.add_option("--log-dir", o.log_dir,
                 "where the dated flight logs go (default: $VIREO_LOG_DIR, else "
                 "$XDG_STATE_HOME/vireo/logs, else ~/.local/state/vireo/logs)");
  app.add_flag("--no-log", o.no_log, "fly without a flight log")->excludes(log);
  app.add_option("--log-thumbnails", c.log_thumbnails,
                 "the log's own thumbnails of the streamed camera: RATE_HZ[:WIDTH_PX[:QUALITY]] "
                 "(0 = none; width 320 and quality 70 when left out; default: the log records "
                 "the thumbnails as streamed)")
      ->check([](const std::string& text) {
        auto t = parse_log_thumbnails(text);
        return t ? std::string() : t.error();
      });
  app.add_flag("--progress", o.progress,
               "show progress (frames, rate, time left) even when stderr is not a terminal");
}

// Fills in what the text options say and the defaults; "" or the operator's one-line error.
std::string finish(CommandLine& c) {
  AgentOptions& o = c.o;
  o.speed = c.speed == "max" ? AgentOptions::Speed::max : AgentOptions::Speed::realtime;
  if (c.seed_opt->count() > 0) o.seed = c.seed;
  if (!c.record.empty()) o.record_dataset = c.record;
  if (!c.estimates.empty()) o.estimates_dir = c.estimates;
  if (!c.select.empty()) o.select = parse_select(c.select).value();
  if (!c.log.empty()) o.log_file = c.log;
  if (!c.log_thumbnails.empty()) o.log_thumbnails = parse_log_thumbnails(c.log_thumbnails).value();
  if (o.source != "sim" && (c.scenario->count() > 0 || c.seed_opt->count() > 0)) {
    return std::string("vireo-agent: ") + (c.scenario->count() > 0 ? "--scenario" : "--seed") +
           " applies only to --source sim (see --help)\n";
  }
  if (o.source == "none" && o.record_dataset) {
    return "vireo-agent: --record-dataset needs a source with frames, not --source none\n";
  }
  if (o.scenarios_dir.empty()) o.scenarios_dir = VIREO_SCENARIO_DIR;
  if (o.controllers_dir.empty()) o.controllers_dir = VIREO_CONTROLLERS_DIR;
  if (!c.gen_key.empty()) {
    o.gen_key = c.gen_key;
  } else if (!o.no_link && o.key_file.empty()) {
    return "vireo-agent: --key FILE is required (make one with: vireo-agent --gen-key FILE),"
           " or pass --no-link\n";
  }
  return {};
}

}  // namespace

ParseOutcome parse_agent_options(int argc, const char* const* argv, const std::string& version) {
  CommandLine c;
  CLI::App app{"vireo-agent: the onboard vision and control agent of Vireo"};
  app.set_version_flag("--version", "vireo-agent " + version);
  add_process_options(app, c);
  add_source_options(app, c);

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
    std::string what = e.what();
    // One line whatever the parser says (some CLI11 messages span lines).
    for (char& ch : what) {
      if (ch == '\n' || ch == '\r') ch = ' ';
    }
    out.text = "vireo-agent: " + what + " (see --help)\n";
    return out;
  }
  if (std::string error = finish(c); !error.empty()) {
    out.exit_code = 2;
    out.text = error;
    return out;
  }
  c.o.version = version;
  for (int i = 0; i < argc; ++i) c.o.command_line += (i ? " " : "") + std::string(argv[i]);
  out.options = c.o;
  return out;
}

}  // namespace vireo::runtime
