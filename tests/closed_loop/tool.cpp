// vireo-closed-loop: one closed-loop run in the simulator against truth (issue 7's bars).
//   vireo-closed-loop SCENARIO [--duration S] [--heading on|off] [--seed N] [--csv FILE]
//                     [--chart FILE.png] [--controllers DIR] [--select-at S] [--box-scale K]
//                     [--latency-frames N] [--no-latency-compensation]
// Prints the Table 3 block (mean, std, RMS, max of the pixel error) and the bar figures.
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "closed_loop/chart.h"
#include "closed_loop/harness.h"
#include "io/png.h"
#include "io/sources.h"
#include "sim/source.h"

int main(int argc, char** argv) {
  using namespace vireo;
  std::string scenario, csv_file, chart_file, heading = "auto";
  closed_loop::RunConfig config;
  config.controllers_dir = VIREO_CONTROLLERS_DIR;
  bool duration_set = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "vireo-closed-loop: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--duration") {
      config.duration_s = std::stod(value());
      duration_set = true;
    } else if (a == "--heading") {
      heading = value();
    } else if (a == "--seed") {
      config.seed = std::stoull(value());
    } else if (a == "--csv") {
      csv_file = value();
    } else if (a == "--chart") {
      chart_file = value();
    } else if (a == "--controllers") {
      config.controllers_dir = value();
    } else if (a == "--select-at") {
      config.select_at_s = std::stod(value());
    } else if (a == "--box-scale") {
      config.box_scale = std::stod(value());
    } else if (a == "--latency-frames") {
      config.latency_frames = std::stoi(value());
    } else if (a == "--no-latency-compensation") {
      config.compensate_latency = false;
    } else if (!a.empty() && a[0] != '-' && scenario.empty()) {
      scenario = a;
    } else {
      std::cerr
          << "usage: vireo-closed-loop SCENARIO [--duration S] [--heading on|off|auto] "
             "[--seed N] [--csv FILE] [--chart FILE.png] [--controllers DIR] "
             "[--select-at S] [--box-scale K] [--latency-frames N] [--no-latency-compensation]\n"
             "  --heading auto (default): on for the manual pilot, off otherwise\n";
      return a == "--help" ? 0 : 2;
    }
  }
  if (scenario.empty()) {
    std::cerr << "vireo-closed-loop: which scenario? (" << VIREO_SCENARIO_DIR << ")\n";
    return 2;
  }
  const auto s = sim::load_scenario(scenario, VIREO_SCENARIO_DIR);
  if (!s.ok()) {
    std::cerr << "vireo-closed-loop: " << s.error() << "\n";
    return 1;
  }
  if (!duration_set) config.duration_s = s->duration_s;
  if (heading != "on" && heading != "off" && heading != "auto") {
    std::cerr << "vireo-closed-loop: --heading on|off|auto, got '" << heading << "'\n";
    return 2;
  }
  config.heading_enabled =
      heading == "on" || (heading == "auto" && closed_loop::heading_by_default(*s));
  const closed_loop::RunResult r = closed_loop::run(*s, config);
  if (!r.error.empty()) {
    std::cerr << "vireo-closed-loop: " << r.error << "\n";
    return 1;
  }
  std::cout << "vireo-closed-loop " << scenario << " --duration " << config.duration_s
            << " --heading " << (config.heading_enabled ? "on" : "off") << " --latency-frames "
            << config.latency_frames
            << (config.compensate_latency ? "" : " --no-latency-compensation") << "  (selection "
            << r.selection << " at " << config.select_at_s << " s)\n\n"
            << closed_loop::table(r);
  if (!csv_file.empty()) {
    std::ofstream out(csv_file);
    out << closed_loop::csv(r);
    if (!out) {
      std::cerr << "vireo-closed-loop: cannot write " << csv_file << "\n";
      return 1;
    }
  }
  if (!chart_file.empty()) {
    const std::string why = io::write_png(chart_file, closed_loop::chart(r));
    if (!why.empty()) {
      std::cerr << "vireo-closed-loop: " << why << "\n";
      return 1;
    }
  }
  return 0;
}
