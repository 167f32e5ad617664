// vireo-groundstation's command line: help, version, and one clear line for bad values.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "app/options.h"
#include "test_files.h"

namespace vireo::gstest {
namespace {

gsapp::OptionsOutcome parse(std::vector<std::string> args) {
  args.insert(args.begin(), "vireo-groundstation");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  return gsapp::parse_groundstation_options(static_cast<int>(argv.size()), argv.data(), "1.2.3");
}

bool one_line(const std::string& text) {
  return !text.empty() && text.find('\n') == text.size() - 1;
}

TEST(GroundStationOptions, NoArgumentsRunsWithNothingGiven) {
  const auto o = parse({});
  ASSERT_TRUE(o.options);
  EXPECT_TRUE(o.options->agent.empty());
  EXPECT_TRUE(o.options->key_file.empty());
}

TEST(GroundStationOptions, AgentAndKeyAreTaken) {
  TestFiles files;
  ASSERT_TRUE(files.ok());
  const auto o = parse({"--agent", "127.0.0.1:47800", "--key", files.keyFile().toStdString()});
  ASSERT_TRUE(o.options) << o.text;
  EXPECT_EQ(o.options->agent, "127.0.0.1:47800");
  EXPECT_EQ(o.options->key_file, files.keyFile().toStdString());
}

TEST(GroundStationOptions, HelpAndVersionExitZero) {
  const auto help = parse({"--help"});
  EXPECT_FALSE(help.options);
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.text.find("--agent"), std::string::npos);
  const auto version = parse({"--version"});
  EXPECT_FALSE(version.options);
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.text, "vireo-groundstation 1.2.3\n");
}

TEST(GroundStationOptions, BadValuesExitNonZeroWithOneLine) {
  for (const auto& args : std::vector<std::vector<std::string>>{{"--bogus"},
                                                                {"--agent", "no-port"},
                                                                {"--agent", "127.0.0.1:99999"},
                                                                {"--agent", "127.0.0.1:0"},
                                                                {"--key", "/nonexistent/vireo.key"},
                                                                {"--agent"}}) {
    const auto o = parse(args);
    EXPECT_FALSE(o.options) << args[0];
    EXPECT_NE(o.exit_code, 0) << args[0];
    EXPECT_TRUE(one_line(o.text)) << o.text;
    EXPECT_EQ(o.text.rfind("vireo-groundstation: ", 0), 0u) << o.text;
  }
  const auto key = parse({"--key", "/nonexistent/vireo.key"});
  EXPECT_NE(key.text.find("key file /nonexistent/vireo.key"), std::string::npos) << key.text;
}

TEST(GroundStationOptions, ScreenshotTakesAFileAndADelay) {
  const auto o = parse({"--screenshot", "/tmp/gs.png", "--screenshot-after", "2.5"});
  ASSERT_TRUE(o.options) << o.text;
  EXPECT_EQ(o.options->screenshot_file, "/tmp/gs.png");
  EXPECT_DOUBLE_EQ(o.options->screenshot_after_s, 2.5);
  EXPECT_DOUBLE_EQ(parse({"--screenshot", "a.png"}).options->screenshot_after_s, 5.0);
  EXPECT_TRUE(parse({}).options->screenshot_file.empty());
  // A delay without a file, or a negative one, is a mistake.
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"--screenshot-after", "2"}, {"--screenshot", "a.png", "--screenshot-after", "-1"}}) {
    const auto bad = parse(args);
    EXPECT_FALSE(bad.options) << args[0];
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_TRUE(one_line(bad.text)) << bad.text;
  }
}

}  // namespace
TEST(GroundStationOptions, PanelAndCameraAreTakenAndAnUnknownPanelRefused) {
  const auto o = parse({"--panel", "tracking", "--camera", "cam_track"});
  ASSERT_TRUE(o.options) << o.text;
  EXPECT_EQ(o.options->panel, "tracking");
  EXPECT_EQ(o.options->camera, "cam_track");
  const auto bad = parse({"--panel", "radar"});
  EXPECT_FALSE(bad.options);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(one_line(bad.text)) << bad.text;
  EXPECT_NE(bad.text.find("radar"), std::string::npos) << bad.text;
}

}  // namespace vireo::gstest
