// The vireo-log binary itself: exit codes and what it prints (VIREO_LOG_TOOL is its path).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "csv_reader.h"
#include "log_fixture.h"

namespace vireo::logread {
namespace {

using namespace logtest;

struct ToolRun {
  int exit_code = -1;
  std::string out;  // stdout and stderr
};

ToolRun run(const std::string& args) {
  const std::string command = std::string(VIREO_LOG_TOOL) + " " + args + " 2>&1";
  ToolRun r;
  std::FILE* p = popen(command.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

bool contains(const std::string& text, const std::string& what) {
  return text.find(what) != std::string::npos;
}

TEST(VireoLogTool, InfoEventsExportThumbnailsAndCheckOnAGoodFile) {
  TempDir dir;
  const fs::path file = dir.path / "flight.mcap";
  const Written w = write_log(file);
  const std::string f = file.string();
  // VIREO_LOGREAD_SAMPLE=PATH keeps a copy (docs/vireo-log.md quotes vireo-log on it).
  if (const char* keep = std::getenv("VIREO_LOGREAD_SAMPLE")) fs::copy_file(file, keep);

  ToolRun info = run("info " + f);
  EXPECT_EQ(info.exit_code, 0) << info.out;
  EXPECT_TRUE(contains(info.out, "duration: 9.980 s")) << info.out;
  EXPECT_TRUE(contains(info.out, "/vehicle_state")) << info.out;
  EXPECT_TRUE(contains(info.out, "      500      50.00")) << info.out;
  EXPECT_TRUE(contains(info.out, "agent_version: 0.9.0-test")) << info.out;

  ToolRun events = run("events " + f);
  EXPECT_EQ(events.exit_code, 0) << events.out;
  EXPECT_TRUE(contains(events.out, "stop  \"operator\"")) << events.out;

  ToolRun csv = run("export " + f + " --channel /vehicle_state");
  EXPECT_EQ(csv.exit_code, 0);
  EXPECT_EQ(parse_csv(csv.out).size(), 501u);
  ToolRun to_file =
      run("export " + f + " --channel /tracking_state -o " + (dir.path / "t.csv").string());
  EXPECT_EQ(to_file.exit_code, 0) << to_file.out;
  const auto t_csv = read_bytes(dir.path / "t.csv");
  EXPECT_EQ(parse_csv(std::string(t_csv.begin(), t_csv.end())).size(), 301u);

  ToolRun thumbs = run("thumbnails " + f + " -o " + (dir.path / "thumbs").string());
  EXPECT_EQ(thumbs.exit_code, 0) << thumbs.out;
  EXPECT_TRUE(contains(thumbs.out, "20 images written to")) << thumbs.out;
  const auto& [t0, image0] = w.images.front();
  EXPECT_EQ(read_bytes(dir.path / "thumbs" / "thumbnail" / (std::to_string(t0) + ".jpeg")),
            image0.data);

  ToolRun check = run("check " + f);
  EXPECT_EQ(check.exit_code, 0) << check.out;
  EXPECT_TRUE(check.out.starts_with("ok: ")) << check.out;
}

TEST(VireoLogTool, ExitCodesForBadUsageMissingFilesAndDamage) {
  TempDir dir;
  const fs::path file = dir.path / "flight.mcap";
  write_log(file);
  const std::string f = file.string();

  ToolRun unknown = run("export " + f + " --channel /nope");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_TRUE(contains(unknown.out, "no channel '/nope'; the channels are:")) << unknown.out;
  EXPECT_TRUE(contains(unknown.out, "\n  /vehicle_state")) << unknown.out;

  EXPECT_EQ(run("").exit_code, 2);
  EXPECT_EQ(run("frobnicate " + f).exit_code, 2);
  EXPECT_EQ(run("export " + f).exit_code, 2);  // no --channel

  ToolRun missing = run("info " + (dir.path / "none.mcap").string());
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_TRUE(contains(missing.out, "none.mcap: cannot open: No such file or directory"))
      << missing.out;

  auto bytes = read_bytes(file);
  bytes[bytes.size() / 2] ^= 0x01;
  write_bytes(dir.path / "bad.mcap", bytes);
  ToolRun bad = run("check " + (dir.path / "bad.mcap").string());
  EXPECT_EQ(bad.exit_code, 1) << bad.out;
  EXPECT_TRUE(contains(bad.out, "invalid (")) << bad.out;

  bytes = read_bytes(file);
  bytes.resize(bytes.size() / 2);
  write_bytes(dir.path / "cut.mcap", bytes);
  ToolRun cut = run("info " + (dir.path / "cut.mcap").string());
  EXPECT_EQ(cut.exit_code, 0) << cut.out;
  EXPECT_TRUE(contains(cut.out, "crashed or cut short: recovered ")) << cut.out;
  EXPECT_EQ(run("check " + (dir.path / "cut.mcap").string()).exit_code, 1);
}

}  // namespace
}  // namespace vireo::logread
