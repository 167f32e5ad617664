// runtime::parse_agent_options: the agent's command line (design.md §3.1) without a process.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "runtime/flight_log.h"
#include "runtime/options.h"

namespace {

using vireo::runtime::parse_agent_options;
using vireo::runtime::ParseOutcome;

ParseOutcome parse(std::vector<std::string> args) {
  args.insert(args.begin(), "vireo-agent");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  return parse_agent_options(static_cast<int>(argv.size()), argv.data(), "1.2.3");
}

long newlines(const std::string& s) {
  return std::count(s.begin(), s.end(), '\n');
}

// A bad command line: no options, exit code 2, and exactly one line that names the culprit.
void expect_one_line_error(const std::vector<std::string>& args, const std::string& names) {
  SCOPED_TRACE(::testing::PrintToString(args));
  const ParseOutcome out = parse(args);
  EXPECT_FALSE(out.options.has_value());
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_EQ(newlines(out.text), 1) << out.text;
  EXPECT_EQ(out.text.back(), '\n');
  EXPECT_EQ(out.text.rfind("vireo-agent: ", 0), 0u) << out.text;
  EXPECT_NE(out.text.find(names), std::string::npos) << out.text;
}

TEST(ParseAgentOptions, HelpListsTheOptionsAndExitsZero) {
  const ParseOutcome out = parse({"--help"});
  EXPECT_FALSE(out.options.has_value());
  EXPECT_EQ(out.exit_code, 0);
  for (const char* option : {"--listen", "--gs", "--key", "--no-link", "--duration", "--vehicle-id",
                             "--health-rate", "--gen-key", "--version"}) {
    EXPECT_NE(out.text.find(option), std::string::npos) << option;
  }
  EXPECT_EQ(parse({"-h"}).exit_code, 0);
}

TEST(ParseAgentOptions, VersionPrintsOneLineAndExitsZero) {
  const ParseOutcome out = parse({"--version"});
  EXPECT_FALSE(out.options.has_value());
  EXPECT_EQ(out.exit_code, 0);
  EXPECT_EQ(out.text, "vireo-agent 1.2.3\n");
}

TEST(ParseAgentOptions, MissingKeySaysHowToMakeOne) {
  const ParseOutcome out = parse({});
  EXPECT_FALSE(out.options.has_value());
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_EQ(out.text,
            "vireo-agent: --key FILE is required (make one with: vireo-agent --gen-key FILE),"
            " or pass --no-link\n");
}

TEST(ParseAgentOptions, DefaultsWithAKey) {
  const ParseOutcome out = parse({"--key", "k.key"});
  ASSERT_TRUE(out.options.has_value()) << out.text;
  EXPECT_EQ(out.exit_code, 0);
  EXPECT_EQ(out.options->key_file, "k.key");
  EXPECT_EQ(out.options->listen, "0.0.0.0:47800");
  EXPECT_TRUE(out.options->gs.empty());
  EXPECT_FALSE(out.options->no_link);
  EXPECT_EQ(out.options->duration_s, 0.0);
  EXPECT_EQ(out.options->vehicle_id, 1);
  EXPECT_EQ(out.options->health_rate_hz, 10.0);
  EXPECT_FALSE(out.options->gen_key.has_value());
}

TEST(ParseAgentOptions, EveryOptionIsRead) {
  const ParseOutcome out =
      parse({"--key", "/tmp/k", "--listen", "127.0.0.1:47900", "--gs", "127.0.0.1:47901", "--gs",
             "[::1]:47902", "--duration", "2.5", "--vehicle-id", "65535", "--health-rate", "50"});
  ASSERT_TRUE(out.options.has_value()) << out.text;
  const auto& o = *out.options;
  EXPECT_EQ(o.key_file, "/tmp/k");
  EXPECT_EQ(o.listen, "127.0.0.1:47900");
  EXPECT_EQ(o.gs, (std::vector<std::string>{"127.0.0.1:47901", "[::1]:47902"}));
  EXPECT_EQ(o.duration_s, 2.5);
  EXPECT_EQ(o.vehicle_id, 65535);
  EXPECT_EQ(o.health_rate_hz, 50.0);
}

TEST(ParseAgentOptions, NoLinkNeedsNoKey) {
  const ParseOutcome out = parse({"--no-link", "--health-rate", "1"});
  ASSERT_TRUE(out.options.has_value()) << out.text;
  EXPECT_TRUE(out.options->no_link);
  EXPECT_EQ(out.options->health_rate_hz, 1.0);
}

TEST(ParseAgentOptions, GenKeyNeedsNoKey) {
  const ParseOutcome out = parse({"--gen-key", "/tmp/new.key"});
  ASSERT_TRUE(out.options.has_value()) << out.text;
  ASSERT_TRUE(out.options->gen_key.has_value());
  EXPECT_EQ(*out.options->gen_key, "/tmp/new.key");
}

TEST(ParseAgentOptions, BadVehicleIdIsOneLine) {
  for (const char* bad : {"0", "65536", "-1", "abc", "1.5", "", "99999999999999999999"}) {
    expect_one_line_error({"--key", "k", "--vehicle-id", bad}, "--vehicle-id");
  }
  expect_one_line_error({"--key", "k", "--vehicle-id"}, "--vehicle-id");
}

TEST(ParseAgentOptions, VehicleIdErrorSaysWhatIsWrong) {
  EXPECT_NE(parse({"--key", "k", "--vehicle-id", "abc"}).text.find("'abc' is not an integer"),
            std::string::npos);
  EXPECT_NE(parse({"--key", "k", "--vehicle-id", "0"}).text.find("'0' is outside 1..65535"),
            std::string::npos);
}

TEST(ParseAgentOptions, HealthRateOutOfRangeIsOneLine) {
  for (const char* bad : {"0", "0.99", "50.01", "500", "-10", "nan", "inf", "-inf", "fast"}) {
    expect_one_line_error({"--key", "k", "--health-rate", bad}, "--health-rate");
  }
  EXPECT_NE(parse({"--key", "k", "--health-rate", "500"}).text.find("'500' is outside 1..50"),
            std::string::npos);
  EXPECT_NE(parse({"--key", "k", "--health-rate", "nan"}).text.find("'nan' is not a finite number"),
            std::string::npos);
}

TEST(ParseAgentOptions, BadDurationIsOneLine) {
  for (const char* bad : {"-1", "nan", "inf", "1e300", "soon"}) {
    expect_one_line_error({"--key", "k", "--duration", bad}, "--duration");
  }
}

TEST(ParseAgentOptions, BadAddressesAreOneLine) {
  expect_one_line_error({"--key", "k", "--listen", "47800"}, "--listen");
  expect_one_line_error({"--key", "k", "--listen", "127.0.0.1:99999"}, "--listen");
  expect_one_line_error({"--key", "k", "--gs", "127.0.0.1:"}, "--gs");
}

TEST(ParseAgentOptions, UnknownOptionIsOneLine) {
  expect_one_line_error({"--key", "k", "--bogus"}, "--bogus");
  expect_one_line_error({"--key", "k", "stray"}, "stray");
}

}  // namespace

namespace {

TEST(ParseAgentOptions, SelectIsCameraBoxAndSeconds) {
  const ParseOutcome out =
      parse({"--no-link", "--source", "sim", "--select", "cam_track:300.5,200,40,30@2.5"});
  ASSERT_TRUE(out.options.has_value()) << out.text;
  ASSERT_TRUE(out.options->select.has_value());
  const auto& s = *out.options->select;
  EXPECT_EQ(s.camera, "cam_track");
  EXPECT_DOUBLE_EQ(s.x_px, 300.5);
  EXPECT_DOUBLE_EQ(s.y_px, 200);
  EXPECT_DOUBLE_EQ(s.width_px, 40);
  EXPECT_DOUBLE_EQ(s.height_px, 30);
  EXPECT_DOUBLE_EQ(s.at_s, 2.5);
  const ParseOutcome est = parse({"--no-link", "--estimates", "/tmp/x"});
  ASSERT_TRUE(est.options.has_value());
  EXPECT_EQ(est.options->estimates_dir, std::filesystem::path("/tmp/x"));
}

TEST(ParseAgentOptions, BadSelectSaysWhatTheFormIs) {
  for (const char* bad :
       {"cam_track", "cam_track:1,2,3@0", ":1,2,3,4@0", "cam_track:1,2,3,4", "cam_track:1,2,3,4@x",
        "cam_track:a,2,3,4@0", "cam_track:1,2,3,4@1s", "cam_track:1,2,nan,4@0"}) {
    expect_one_line_error({"--no-link", "--select", bad}, "is not CAMERA:X,Y,W,H@SECONDS");
  }
  expect_one_line_error({"--no-link", "--select", "cam_track:1,2,0,4@0"},
                        "W and H must be positive");
  expect_one_line_error({"--no-link", "--select", "cam_track:1,2,3,4@-1"}, "SECONDS must be >= 0");
}

}  // namespace

namespace {

using vireo::runtime::flight_log_path;

// The flight log: on by default into a dated file, --log FILE, --log-dir, --no-log.
TEST(FlightLogOptions, DefaultIsADatedFileInTheLogDirNamedForTheSource) {
  const ParseOutcome out = parse({"--no-link", "--source", "sim", "--scenario", "hover"});
  ASSERT_TRUE(out.options) << out.text;
  EXPECT_FALSE(out.options->no_log);
  EXPECT_EQ(out.options->version, "1.2.3");
  EXPECT_EQ(out.options->command_line, "vireo-agent --no-link --source sim --scenario hover");
  auto o = *out.options;
  o.log_dir = "/var/log/vireo";
  // 2026-12-22 00:01:57 UTC.
  const auto at = std::chrono::system_clock::from_time_t(1797897717);
  EXPECT_EQ(flight_log_path(o, at), "/var/log/vireo/2026-12-22T00-01-57Z_agent_sim-hover.mcap");
  o.source = "dataset:/data/flights/run 3/";
  EXPECT_EQ(flight_log_path(o, at)->filename(), "2026-12-22T00-01-57Z_agent_dataset-run_3.mcap");
}

TEST(FlightLogOptions, LogFileAndNoLog) {
  const ParseOutcome file = parse({"--no-link", "--log", "/tmp/f.mcap"});
  ASSERT_TRUE(file.options) << file.text;
  EXPECT_EQ(flight_log_path(*file.options, {}), "/tmp/f.mcap");
  const ParseOutcome none = parse({"--no-link", "--no-log"});
  ASSERT_TRUE(none.options) << none.text;
  EXPECT_EQ(flight_log_path(*none.options, {}), std::nullopt);
  expect_one_line_error({"--no-link", "--no-log", "--log", "f.mcap"}, "--no-log");
}

}  // namespace

namespace {

using vireo::runtime::describe;

// --log-thumbnails: the log's own thumbnails, RATE_HZ[:WIDTH_PX[:QUALITY]].
TEST(FlightLogOptions, LogThumbnailsDefaultToTheStreamed) {
  const ParseOutcome out = parse({"--no-link"});
  ASSERT_TRUE(out.options) << out.text;
  EXPECT_FALSE(out.options->log_thumbnails.has_value());
  EXPECT_EQ(describe(out.options->log_thumbnails), "as streamed");
}

TEST(FlightLogOptions, LogThumbnailsTakeRateWidthAndQuality) {
  struct Case {
    const char* text;
    double rate_hz;
    int max_width, quality;
    const char* described;
  };
  for (const Case& c : {Case{"2", 2, 320, 70, "2 Hz, 320 px, quality 70"},
                        Case{"5:640", 5, 640, 70, "5 Hz, 640 px, quality 70"},
                        Case{"10:320:80", 10, 320, 80, "10 Hz, 320 px, quality 80"},
                        Case{"0.5:16:1", 0.5, 16, 1, "0.5 Hz, 16 px, quality 1"},
                        Case{"30:4096:100", 30, 4096, 100, "30 Hz, 4096 px, quality 100"},
                        Case{"0", 0, 320, 70, "none"}}) {
    SCOPED_TRACE(c.text);
    const ParseOutcome out = parse({"--no-link", "--log-thumbnails", c.text});
    ASSERT_TRUE(out.options) << out.text;
    ASSERT_TRUE(out.options->log_thumbnails.has_value());
    const auto& t = *out.options->log_thumbnails;
    EXPECT_EQ(t.rate_hz, c.rate_hz);
    EXPECT_EQ(t.max_width, c.max_width);
    EXPECT_EQ(t.quality, c.quality);
    EXPECT_EQ(describe(t), c.described);
  }
}

TEST(FlightLogOptions, BadLogThumbnailsSayWhatIsWrong) {
  const std::pair<const char*, const char*> cases[] = {
      {"", "'': RATE_HZ '' is not a number"},
      {"fast", "'fast': RATE_HZ 'fast' is not a number"},
      {"nan", "'nan': RATE_HZ 'nan' is not a finite number"},
      {"31", "'31': RATE_HZ '31' is outside 0..30"},
      {"-1", "'-1': RATE_HZ '-1' is outside 0..30"},
      {"5:15", "'5:15': WIDTH_PX '15' is outside 16..4096"},
      {"5:4097", "'5:4097': WIDTH_PX '4097' is outside 16..4096"},
      {"5:wide", "'5:wide': WIDTH_PX 'wide' is not an integer"},
      {"5:", "'5:': WIDTH_PX '' is not an integer"},
      {"5:640:0", "'5:640:0': QUALITY '0' is outside 1..100"},
      {"5:640:101", "'5:640:101': QUALITY '101' is outside 1..100"},
      {"5:640:8.5", "'5:640:8.5': QUALITY '8.5' is not an integer"},
      {"1:2:3:4", "'1:2:3:4' is not RATE_HZ[:WIDTH_PX[:QUALITY]]"},
  };
  for (const auto& [bad, why] : cases) {
    SCOPED_TRACE(bad);
    const ParseOutcome out = parse({"--no-link", "--log-thumbnails", bad});
    EXPECT_FALSE(out.options.has_value());
    EXPECT_EQ(out.exit_code, 2);
    EXPECT_EQ(out.text, std::string("vireo-agent: --log-thumbnails: ") + why + " (see --help)\n");
  }
}

TEST(FlightLogOptions, HelpListsTheLogOptions) {
  const ParseOutcome out = parse({"--help"});
  for (const char* option : {"--log", "--log-dir", "--no-log", "--log-thumbnails",
                             "RATE_HZ[:WIDTH_PX[:QUALITY]]", "--select"}) {
    EXPECT_NE(out.text.find(option), std::string::npos) << option;
  }
}

}  // namespace
