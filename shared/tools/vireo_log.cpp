// vireo-log: inspect, export and check flight logs (MCAP, docs/vireo-log.md).
//   vireo-log info FILE
//   vireo-log export FILE --channel NAME [-o out.csv]
//   vireo-log events FILE
//   vireo-log thumbnails FILE -o DIR
//   vireo-log check FILE
// Exit codes: 0 done (check: valid), 1 the file is unreadable or invalid, 2 bad usage (an
// unknown channel included).
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

#include "logread/check.h"
#include "logread/csv_export.h"
#include "logread/events.h"
#include "logread/log.h"
#include "logread/mapped_file.h"
#include "logread/report.h"
#include "logread/summary.h"
#include "tools/guarded_main.h"

namespace {

using namespace vireo;
namespace fs = std::filesystem;

constexpr const char* kTool = "vireo-log";

void fail(const std::string& what) {
  std::fprintf(stderr, "%s: %s\n", kTool, what.c_str());
}

std::optional<logread::Log> open(const std::string& path) {
  auto mapped = logread::map_file(path);
  if (!mapped) {
    fail(mapped.error());
    return std::nullopt;
  }
  auto log = logread::Log::open(path, mapped->bytes, mapped->owner);
  if (!log) {
    fail(log.error());
    return std::nullopt;
  }
  return std::move(*log);
}

void print_problems(const std::vector<std::string>& problems) {
  for (const auto& p : problems) fail(p);
}

int info(const std::string& path) {
  auto log = open(path);
  if (!log) return 1;
  const logread::Summary summary = logread::summarize(*log);
  const logread::Events events = logread::read_events(*log);
  std::fputs(logread::info_text(*log, summary, events).c_str(), stdout);
  return 0;
}

int export_channel(const std::string& path, const std::string& channel, const std::string& out) {
  auto log = open(path);
  if (!log) return 1;
  if (!log->channel(channel)) {
    std::string known;
    for (const auto& c : log->channels()) known += "\n  " + c.topic;
    fail(path + ": no channel '" + channel + "'; the channels are:" + known);
    return 2;
  }
  std::FILE* f = out.empty() ? stdout : std::fopen(out.c_str(), "wb");
  if (!f) {
    fail(out + ": cannot create: " + std::strerror(errno));
    return 1;
  }
  bool write_failed = false;
  auto result = logread::export_csv(*log, channel, [&](std::string_view text) {
    write_failed |= std::fwrite(text.data(), 1, text.size(), f) != text.size();
  });
  const bool close_failed = f != stdout ? std::fclose(f) != 0 : std::fflush(f) != 0;
  if (!result) {
    fail(result.error());
    return 1;
  }
  if (write_failed || close_failed) {
    fail((out.empty() ? std::string("stdout") : out) + ": write failed");
    return 1;
  }
  print_problems(result->problems);
  if (log->recovery()) fail(logread::recovery_line(*log));
  if (!out.empty()) {
    std::fprintf(stderr, "%s: %llu rows to %s\n", kTool,
                 static_cast<unsigned long long>(result->rows), out.c_str());
  }
  return result->problems.empty() ? 0 : 1;
}

int events(const std::string& path) {
  auto log = open(path);
  if (!log) return 1;
  const logread::Summary summary = logread::summarize(*log);
  const logread::Events ev = logread::read_events(*log);
  for (const auto& e : ev.events) {
    std::printf("%s\n", logread::event_line(e, summary.start_ns).c_str());
  }
  print_problems(ev.problems);
  if (log->recovery()) fail(logread::recovery_line(*log));
  return ev.problems.empty() ? 0 : 1;
}

int thumbnails(const std::string& path, const std::string& dir) {
  auto log = open(path);
  if (!log) return 1;
  std::uint64_t written = 0;
  std::vector<std::string> problems;
  auto more = logread::for_each_image(*log, [&](logread::Image&& image) {
    std::string topic = image.topic;
    while (!topic.empty() && topic.front() == '/') topic.erase(0, 1);
    const fs::path folder = fs::path(dir) / (topic.empty() ? "_" : topic);
    std::error_code ec;
    fs::create_directories(folder, ec);
    const fs::path file = folder / (std::to_string(image.log_time_ns) + "." +
                                    (image.format.empty() ? "bin" : image.format));
    std::FILE* f = std::fopen(file.c_str(), "wb");
    const bool ok =
        f && std::fwrite(image.data.data(), 1, image.data.size(), f) == image.data.size();
    if (f && std::fclose(f) != 0) f = nullptr;
    if (!ok || !f) {
      problems.push_back(file.string() + ": cannot write: " + std::strerror(errno));
      return;
    }
    ++written;
  });
  problems.insert(problems.end(), more.begin(), more.end());
  print_problems(problems);
  if (log->recovery()) fail(logread::recovery_line(*log));
  std::printf("%llu images written to %s\n", static_cast<unsigned long long>(written), dir.c_str());
  return problems.empty() ? 0 : 1;
}

int check(const std::string& path) {
  auto mapped = logread::map_file(path);
  if (!mapped) {
    fail(mapped.error());
    return 1;
  }
  const logread::CheckReport report = logread::check_log(path, mapped->bytes);
  if (report.problems.empty()) {
    std::printf(
        "ok: %s: %llu messages on %llu channels in %llu chunks; every CRC matches, the "
        "readers agree, every message matches its schema\n",
        path.c_str(), static_cast<unsigned long long>(report.messages),
        static_cast<unsigned long long>(report.channels),
        static_cast<unsigned long long>(report.chunks));
    return 0;
  }
  for (const auto& p : report.problems) std::printf("%s\n", p.c_str());
  std::printf("%s: invalid (%zu problem%s)\n", path.c_str(), report.problems.size(),
              report.problems.size() == 1 ? "" : "s");
  return 1;
}

int run(int argc, char** argv) {
  CLI::App app{"vireo-log: inspect, export and check Vireo flight logs (MCAP)"};
  app.set_version_flag("--version", std::string("vireo-log ") + VIREO_VERSION);
  app.require_subcommand(1);
  std::string file, channel, out;

  auto* info_cmd = app.add_subcommand("info", "time span, channels, events, controllers, metadata");
  info_cmd->add_option("FILE", file, "flight log (.mcap)")->required();

  auto* export_cmd = app.add_subcommand("export", "one channel as CSV (stdout without -o)");
  export_cmd->add_option("FILE", file, "flight log (.mcap)")->required();
  export_cmd->add_option("--channel", channel, "the channel's topic, e.g. /vehicle_state")
      ->required();
  export_cmd->add_option("-o,--output", out, "CSV file to write");

  auto* events_cmd = app.add_subcommand("events", "one line per event");
  events_cmd->add_option("FILE", file, "flight log (.mcap)")->required();

  auto* thumbs_cmd =
      app.add_subcommand("thumbnails", "write every image as DIR/<topic>/<log_time_ns>.<format>");
  thumbs_cmd->add_option("FILE", file, "flight log (.mcap)")->required();
  thumbs_cmd->add_option("-o,--output", out, "folder to write into")->required();

  auto* check_cmd = app.add_subcommand(
      "check", "every CRC, both readers, every message against its schema; exit 1 if invalid");
  check_cmd->add_option("FILE", file, "flight log (.mcap)")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::CallForVersion&) {
    std::cout << "vireo-log " << VIREO_VERSION << "\n";
    return 0;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) {  // help of a subcommand
      app.exit(e);
      return 0;
    }
    std::fprintf(stderr, "%s: %s (see --help)\n", kTool, e.what());
    return 2;
  }
  if (info_cmd->parsed()) return info(file);
  if (export_cmd->parsed()) return export_channel(file, channel, out);
  if (events_cmd->parsed()) return events(file);
  if (thumbs_cmd->parsed()) return thumbnails(file, out);
  return check(file);
}

}  // namespace

int main(int argc, char** argv) {
  return vireo::tools::guarded_main(kTool, run, argc, argv);
}
