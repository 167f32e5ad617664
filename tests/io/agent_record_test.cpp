// The agent end to end (design.md §3.1): --source sim --record-dataset writes a dataset;
// --source dataset: replays it to the same frames and states (re-recorded, every file is
// byte-identical); the same --seed gives identical dataset bytes; bad sources are one line.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "io/dataset.h"
#include "io/test_support.h"
#include "runtime/source_pump.h"

namespace vireo::io {

using sensor::CameraInfo;
namespace {

namespace fs = std::filesystem;

struct AgentRun {
  int exit_code = -1;
  std::string err;
};

AgentRun agent(const std::string& args, const test::TempDir& tmp) {
  const fs::path err = tmp.path() / "stderr.txt";
  const std::string cmd =
      std::string(VIREO_AGENT_PATH) + " --no-link " + args + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  AgentRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = test::read_file(err);
  return r;
}

const std::string kScenarios = std::string(" --scenarios-dir ") + VIREO_SCENARIO_DIR;

TEST(AgentDataset, RecordedSimulationReplaysToTheSameFramesAndStates) {
  test::TempDir tmp("agent-replay");
  const fs::path a = tmp.path() / "a", b = tmp.path() / "b";
  const AgentRun rec =
      agent("--source sim --scenario manual --duration 1.5 --speed max --record-dataset " +
                a.string() + kScenarios,
            tmp);
  ASSERT_EQ(rec.exit_code, 0) << rec.err;
  EXPECT_NE(rec.err.find("recorded 114 frames into " + a.string()), std::string::npos) << rec.err;
  EXPECT_NE(rec.err.find("duration reached"), std::string::npos) << rec.err;
  const AgentRun replay =
      agent("--source dataset:" + a.string() + " --speed max --record-dataset " + b.string(), tmp);
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  EXPECT_NE(replay.err.find("source finished"), std::string::npos) << replay.err;
  // Re-recording the replay reproduces every file bit for bit: images (lossless PNG of the same
  // pixels), sensor.yaml, the mask, truth, onboard, GPS and pan-tilt rows.
  const auto ha = test::hash_tree(a), hb = test::hash_tree(b);
  EXPECT_EQ(ha.size(), 114u + 4 * 2 + 1 + 4);  // 23 + 23 + 23 + 45 frames
  EXPECT_EQ(ha, hb);
}

TEST(AgentDataset, SameSeedSameBytesOtherSeedOtherBytes) {
  test::TempDir tmp("agent-seed");
  std::map<std::string, std::uint64_t> h[3];
  const char* seeds[3] = {"4", "4", "5"};
  for (int i = 0; i < 3; ++i) {
    const fs::path d = tmp.path() / (i == 0 ? "d0" : i == 1 ? "d1" : "d2");
    const AgentRun r = agent(
        std::string(
            "--source sim --scenario hover-static-target --duration 0.5 --speed max --seed ") +
            seeds[i] + " --record-dataset " + d.string() + kScenarios,
        tmp);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    h[i] = test::hash_tree(d);
  }
  EXPECT_EQ(h[0], h[1]);
  EXPECT_NE(h[0], h[2]);
}

TEST(AgentDataset, DurationCountsDatasetTime) {
  test::TempDir tmp("agent-duration");
  const fs::path a = tmp.path() / "a", b = tmp.path() / "b";
  ASSERT_EQ(agent("--source sim --scenario manual --duration 1 --speed max --record-dataset " +
                      a.string() + kScenarios,
                  tmp)
                .exit_code,
            0);
  const AgentRun r = agent("--source dataset:" + a.string() +
                               " --duration 0.5 --speed max --record-dataset " + b.string(),
                           tmp);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("duration reached"), std::string::npos) << r.err;
  // 0.5 s of a 15, 15, 15, 30 Hz rig: 8 + 8 + 8 + 15 frames.
  EXPECT_NE(r.err.find("recorded 39 frames"), std::string::npos) << r.err;
}

TEST(AgentDataset, RealtimeRunsTakeTheirTime) {
  test::TempDir tmp("agent-realtime");
  const auto t0 = std::chrono::steady_clock::now();
  const AgentRun r =
      agent("--source sim --scenario hover-static-target --duration 1" + kScenarios, tmp);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GE(s, 1.0);
  EXPECT_NE(r.err.find("real time"), std::string::npos) << r.err;
}

TEST(AgentDataset, BadSourcesAreOneClearLine) {
  test::TempDir tmp("agent-bad");
  const auto one_line = [&](const std::string& args, const std::string& expect) {
    const AgentRun r = agent(args, tmp);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
  };
  one_line("--source dataset:" + (tmp.path() / "none").string(),
           "vireo-agent: " + (tmp.path() / "none").string() + ": no such directory");
  one_line("--source sim --scenario acrobatics" + kScenarios,
           "unknown scenario 'acrobatics' (known: ");
  one_line("--source camera", "unknown source 'camera'");
  one_line("--source dataset:/x --scenario manual", "--scenario applies only to --source sim");
  one_line("--source sim --speed warp", "--speed");
  test::write_file(tmp.path() / "bad.yaml", "pilot:\n  mode: fly\n");
  one_line("--source sim --scenario " + (tmp.path() / "bad.yaml").string(),
           (tmp.path() / "bad.yaml").string() +
               ":2: field 'pilot.mode': expected one of manual, waypoints, hover, got 'fly'");
}

TEST(AgentDataset, LongRunsShowFramesRateAndTimeLeft) {
  test::TempDir tmp("agent-progress");
  const AgentRun r =
      agent("--source sim --scenario manual --duration 2 --speed max --progress" + kScenarios, tmp);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Not a terminal here: whole lines (a terminal gets one line rewritten in place).
  EXPECT_NE(r.err.find("\nprogress: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" frames/s, "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" of 2.0 s)"), std::string::npos) << r.err;
}

TEST(ProgressLine, SaysFramesRateShareAndTimeLeft) {
  EXPECT_EQ(runtime::progress_line(1234, 12.5, 7.5, 30.0),
            "1234 frames, 98.7 frames/s, 25% (7.5 of 30.0 s), 38 s left");
  EXPECT_EQ(runtime::progress_line(10, 0.2, 1.0, 30.0),
            "10 frames, 50.0 frames/s, 3% (1.0 of 30.0 s)");
  EXPECT_EQ(runtime::progress_line(10, 2.0, 1.0, 0.0), "10 frames, 5.0 frames/s");
}

TEST(AgentDataset, RecordingRefusesAnExistingDataset) {
  test::TempDir tmp("agent-exists");
  const fs::path a = tmp.path() / "a";
  ASSERT_EQ(
      agent("--source sim --duration 0.2 --speed max --record-dataset " + a.string() + kScenarios,
            tmp)
          .exit_code,
      0);
  const AgentRun r = agent(
      "--source sim --duration 0.2 --speed max --record-dataset " + a.string() + kScenarios, tmp);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("--record-dataset: " + (a / "mav0").string() + " already exists"),
            std::string::npos)
      << r.err;
}

// Issue 14: a frame whose PNG header claims 1000000 x 1000000 (libpng's limit, 1 TB of grey) used
// to be allocated on the source thread, and the cv::Exception ended the agent with
// std::terminate (100000 x 100000, 10 GB, may even be granted and then filled). Now the replay
// stops with the file, its size and the camera's, exit code 1, and the estimates before it are
// kept.
TEST(AgentDataset, AFrameClaimingAHugeSizeEndsTheReplayWithOneLineNotACrash) {
  test::TempDir tmp("agent-huge-frame");
  const fs::path data = tmp.path() / "data", est = tmp.path() / "est";
  ASSERT_EQ(agent("--source sim --scenario manual --duration 0.5 --speed max --record-dataset " +
                      data.string() + kScenarios,
                  tmp)
                .exit_code,
            0);
  auto reader = DatasetReader::open(data);
  ASSERT_TRUE(reader.ok()) << reader.error();
  const int omni = camera_index(reader->cameras(), "cam_omni");
  ASSERT_GE(omni, 0);
  ASSERT_GE(reader->frames(omni).size(), 4u);
  const fs::path bad = reader->image_path(omni, reader->frames(omni)[2]);
  const CameraInfo& cam = reader->cameras()[static_cast<std::size_t>(omni)];
  test::write_png_claiming(bad, 1000000, 1000000);
  const AgentRun r =
      agent("--source dataset:" + data.string() + " --speed max --estimates " + est.string(), tmp);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("vireo-agent: source failed: " + bad.string() + ": 1000000x1000000, " +
                       "sensor.yaml says " + std::to_string(cam.width) + "x" +
                       std::to_string(cam.height) + "\n"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("] stopped\n"), std::string::npos) << r.err;
  // The two omni frames before the bad one have their attitude rows (and a header).
  const std::string rows = test::read_file(est / "attitude.csv");
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), 3) << rows;
}

}  // namespace
}  // namespace vireo::io

namespace vireo::io {
namespace {

// design.md §3.2: a dataset the simulator records replays through --source dataset: to the same
// estimates, loop by loop, as the live run that recorded it.
TEST(AgentDataset, ReplayGivesTheSameEstimatesAsTheLiveRun) {
  test::TempDir tmp("agent-estimates");
  const fs::path data = tmp.path() / "data", live = tmp.path() / "live",
                 replay = tmp.path() / "replay";
  AgentRun r = agent("--source sim --scenario manual --duration 2 --speed max --record-dataset " +
                         data.string() + " --estimates " + live.string() + kScenarios,
                     tmp);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = agent("--source dataset:" + data.string() + " --speed max --estimates " + replay.string(),
            tmp);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"attitude.csv", "stereo.csv", "tracking.csv"}) {
    SCOPED_TRACE(name);
    const std::string a = test::read_file(live / name), b = test::read_file(replay / name);
    EXPECT_EQ(a, b);
    // A header and one row per frame of that loop's camera (15 Hz or 30 Hz for 2 s).
    const auto rows = std::count(a.begin(), a.end(), '\n') - 1;
    EXPECT_GE(rows, std::string(name) == "tracking.csv" ? 55 : 28) << a.substr(0, 300);
  }
  // The estimates are estimates: most attitude and stereo rows are valid.
  const std::string att = test::read_file(live / "attitude.csv");
  EXPECT_EQ(att.rfind("timestamp_ns,roll_rad,pitch_rad,yaw_rad,valid,", 0), 0u);
  const std::string st = test::read_file(live / "stereo.csv");
  EXPECT_EQ(st.rfind("timestamp_ns,height_m,x_m,y_m,yaw_rad,valid,", 0), 0u);
}

}  // namespace
}  // namespace vireo::io
