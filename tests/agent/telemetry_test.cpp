// The agent's telemetry and live tuning over the real link: vehicle state and thumbnails from
// the simulator, thumbnail settings from the ground station, and controller install / reject /
// rollback (issues 3 and 6), against the real vireo-agent process.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "agent/live_agent.h"
#include "control/controller_set.h"
#include "protocol/codec.h"
#include "protocol/thumbnail.h"

namespace vireo::testing {
namespace {

using namespace std::chrono_literals;
using Status = protocol::CommandOutcome::Status;
using protocol::CommandKind;
using protocol::ContentKind;

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

const protocol::ControllerStatus* slot(const protocol::AgentHealth& h, const std::string& name) {
  for (const auto& c : h.controllers) {
    if (c.slot == name) return &c;
  }
  return nullptr;
}

class Telemetry : public LiveAgent {
 protected:
  void start_sim(const std::string& scenario = "manual") {
    start({"--source", "sim", "--scenario", scenario});
    ASSERT_TRUE(gs_->wait_connected(5s)) << agent_->stderr_text();
    // The simulator builds its world on the source thread first.
    ASSERT_TRUE(gs_->wait_health(
        0, [](const auto& h) { return !h.cameras.empty(); }, 10s));
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (gs_->vehicle_states().empty() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(10ms);
    }
  }
  // Thumbnails that arrived during `window` from now, decoded.
  std::vector<protocol::Thumbnail> thumbnails_during(std::chrono::milliseconds window) {
    const std::size_t before = gs_->thumbnails().size();
    std::this_thread::sleep_for(window);
    const auto all = gs_->thumbnails();
    std::vector<protocol::Thumbnail> out;
    for (std::size_t k = before; k < all.size(); ++k) {
      auto t = protocol::decode_thumbnail(all[k]);
      EXPECT_TRUE(t.ok()) << t.error();
      if (t.ok()) out.push_back(std::move(*t));
    }
    return out;
  }
  std::optional<protocol::CommandOutcome> set_thumbnails(protocol::SetThumbnails s) {
    return gs_->command(CommandKind::set_thumbnails, protocol::encode_struct(s), 3s);
  }
  // Sends `json` as a controller file and asks for it in `slot`.
  std::optional<protocol::CommandOutcome> set_controller(const std::string& slot,
                                                         const std::string& json) {
    const auto id = gs_->send_transfer(ContentKind::controller_json,
                                       std::vector<std::uint8_t>(json.begin(), json.end()));
    const auto sha = control::sha256(json);
    protocol::SetController c{slot, id, std::vector<std::uint8_t>(sha.begin(), sha.end())};
    return gs_->command(CommandKind::set_controller, protocol::encode_struct(c), 3s);
  }
  std::optional<protocol::AgentHealth> health_where(
      const std::function<bool(const protocol::AgentHealth&)>& pred) {
    return gs_->wait_health(link::steady_now_ns(), pred, 3s);
  }
};

TEST_F(Telemetry, VehicleStateArrivesAt20HzWithOnboardTruthAndPlatform) {
  start_sim();
  std::this_thread::sleep_for(500ms);
  const std::size_t before = gs_->vehicle_states().size();
  std::this_thread::sleep_for(2000ms);
  const auto states = gs_->vehicle_states();
  const double rate = static_cast<double>(states.size() - before) / 2.0;
  EXPECT_NEAR(rate, 20.0, 3.0);
  ASSERT_FALSE(states.empty());
  for (std::size_t k = before; k < states.size(); ++k) {
    const auto& s = states[k];
    ASSERT_EQ(s.onboard.valid, 1);
    ASSERT_EQ(s.truth.valid, 1);
    ASSERT_EQ(s.pantilt_valid, 1);
    // The manual scenario flies at 20 m; the onboard estimate stays near the truth.
    EXPECT_NEAR(-s.truth.down_m, 20.0, 3.0);
    EXPECT_NEAR(s.onboard.roll_rad, s.truth.roll_rad, 3 * M_PI / 180);
    EXPECT_NEAR(s.onboard.pitch_rad, s.truth.pitch_rad, 3 * M_PI / 180);
    EXPECT_NEAR(s.pan_cmd, 127.5, 0.01);  // the scenario's platform commands, untouched
    EXPECT_NEAR(s.tilt_cmd, 159.375, 0.01);
    if (k > before) {
      EXPECT_GE(s.stamp_ns, states[k - 1].stamp_ns);
    }
  }
  const auto h = gs_->last_health();
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->source.rfind("sim:manual", 0), 0u) << h->source;
  ASSERT_EQ(h->cameras.size(), 4u);
  EXPECT_EQ(h->cameras[0].name, "cam_omni");
  EXPECT_EQ(h->cameras[0].width, 640);
  EXPECT_EQ(h->thumbnails, protocol::SetThumbnails{});
}

TEST_F(Telemetry, OmniThumbnailsByDefaultAt10HzThatDecode) {
  start_sim();
  std::this_thread::sleep_for(500ms);
  const auto thumbs = thumbnails_during(2000ms);
  EXPECT_NEAR(static_cast<double>(thumbs.size()) / 2.0, 10.0, 2.0);
  ASSERT_FALSE(thumbs.empty());
  for (const auto& t : thumbs) {
    EXPECT_EQ(t.info.camera, "cam_omni");
    EXPECT_EQ(t.info.full_width, 640);
    EXPECT_EQ(t.info.full_height, 480);
    EXPECT_EQ(t.info.width, 320);
    EXPECT_EQ(t.info.height, 240);
    const cv::Mat image = cv::imdecode(t.jpeg, cv::IMREAD_COLOR);
    ASSERT_EQ(image.cols, 320);
    ASSERT_EQ(image.rows, 240);
    // A rendered mirror image, not a blank frame.
    cv::Scalar mean, dev;
    cv::meanStdDev(image, mean, dev);
    EXPECT_GT(dev[0], 10.0);
  }
  for (std::size_t k = 1; k < thumbs.size(); ++k) {
    EXPECT_GT(thumbs[k].info.frame_sequence, thumbs[k - 1].info.frame_sequence);
  }
}

TEST_F(Telemetry, GroundStationChoosesCameraSizeQualityAndRate) {
  start_sim();
  auto r = set_thumbnails({"cam_track", 160, 40, 5});
  ASSERT_TRUE(r.has_value());
  ASSERT_EQ(r->status, Status::applied) << r->reason;
  std::this_thread::sleep_for(300ms);
  const auto thumbs = thumbnails_during(2000ms);
  EXPECT_NEAR(static_cast<double>(thumbs.size()) / 2.0, 5.0, 1.5);
  for (const auto& t : thumbs) {
    EXPECT_EQ(t.info.camera, "cam_track");
    EXPECT_EQ(t.info.width, 160);
    EXPECT_EQ(t.info.height, 120);
  }
  auto h = health_where([](const auto& h) { return h.thumbnails.camera == "cam_track"; });
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->thumbnails, (protocol::SetThumbnails{"cam_track", 160, 40, 5}));

  r = set_thumbnails({"cam_nope", 320, 70, 10});
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->status, Status::rejected);
  EXPECT_EQ(r->reason,
            "set_thumbnails: camera 'cam_nope' unknown (cam_omni, cam_left, cam_right, cam_track)");
  r = set_thumbnails({"cam_omni", 320, 0, 10});
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->reason, "set_thumbnails: quality 0 outside 1..100");
  r = set_thumbnails({"cam_omni", 8, 70, 10});
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->reason, "set_thumbnails: max_width 8 outside 16..4096");
  r = set_thumbnails({"cam_omni", 320, 70, 31});
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->reason, "set_thumbnails: rate_hz 31.000000 outside 0..30");
  // Rate 0 switches them off.
  r = set_thumbnails({"cam_omni", 320, 70, 0});
  ASSERT_TRUE(r.has_value());
  ASSERT_EQ(r->status, Status::applied);
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(thumbnails_during(1000ms).size(), 0u);
}

TEST_F(Telemetry, ControllerInstallRejectAndRollback) {
  start_sim();
  const std::string pan_v1 = read_text(std::filesystem::path(VIREO_CONTROLLERS_DIR) / "pan.json");
  auto h = health_where([](const auto& h) { return h.controllers.size() == 3; });
  ASSERT_TRUE(h.has_value());
  ASSERT_NE(slot(*h, "pan"), nullptr);
  EXPECT_EQ(slot(*h, "pan")->version, 1u);
  const auto sha_v1 = control::sha256(pan_v1);
  EXPECT_EQ(slot(*h, "pan")->sha256, std::vector<std::uint8_t>(sha_v1.begin(), sha_v1.end()));

  // A new version is installed and acked; health reports it running.
  const std::string pan_v2 = replace(pan_v1, "\"version\": 1", "\"version\": 2");
  auto r = set_controller("pan", pan_v2);
  ASSERT_TRUE(r.has_value());
  ASSERT_EQ(r->status, Status::applied) << r->reason;
  h = health_where([](const auto& h) { return slot(h, "pan") && slot(h, "pan")->version == 2; });
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(slot(*h, "pan")->history, 2);
  EXPECT_TRUE(agent_->wait_for_stderr("controller pan: version 2 installed", 1s));

  // An invalid one is rejected whole with the field; version 2 keeps running.
  const std::string bad = replace(replace(pan_v2, "\"version\": 2", "\"version\": 3"),
                                  "\"range\": [-320, 320]", "\"range\": [320, -320]");
  r = set_controller("pan", bad);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->status, Status::rejected);
  EXPECT_EQ(r->reason.rfind("set_controller: pan: inputs[0].range: ", 0), 0u) << r->reason;
  // Not newer than what ran; an unknown slot; a file never sent.
  r = set_controller("pan", pan_v2);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->reason,
            "set_controller: pan: version: version 2 is not above 2, the highest installed "
            "[version_not_newer]");
  r = set_controller("roll", pan_v2);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->reason, "set_controller: unknown slot 'roll' (pan, tilt or heading)");
  const auto never = control::sha256("never sent");
  protocol::SetController missing{"pan", 99, std::vector<std::uint8_t>(never.begin(), never.end())};
  r = gs_->command(CommandKind::set_controller, protocol::encode_struct(missing), 3s);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->reason.rfind("set_controller: no controller file with sha256 " +
                                control::hex(never, 4) + "... received",
                            0),
            0u)
      << r->reason;
  h = health_where([](const auto& h) { return slot(h, "pan") != nullptr; });
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(slot(*h, "pan")->version, 2u);

  // One command rolls back to version 1; an unknown version is refused.
  r = gs_->command(CommandKind::rollback_controller,
                   protocol::encode_struct(protocol::RollbackController{"pan", 1}), 3s);
  ASSERT_TRUE(r.has_value());
  ASSERT_EQ(r->status, Status::applied) << r->reason;
  h = health_where([](const auto& h) { return slot(h, "pan") && slot(h, "pan")->version == 1; });
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(slot(*h, "pan")->sha256, std::vector<std::uint8_t>(sha_v1.begin(), sha_v1.end()));
  r = gs_->command(CommandKind::rollback_controller,
                   protocol::encode_struct(protocol::RollbackController{"pan", 7}), 3s);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->status, Status::rejected);
  EXPECT_NE(r->reason.find("version_unknown"), std::string::npos) << r->reason;
  EXPECT_TRUE(agent_->wait_for_stderr("controller pan: rolled back to version 1", 1s));
}

TEST(VireoAgentControllers, AMissingOrBadControllerStopsItAtStart) {
  TempDir dir;
  std::filesystem::copy(VIREO_CONTROLLERS_DIR, dir.path() / "c");
  std::filesystem::remove(dir.path() / "c" / "tilt.json");
  auto r = run_agent({"--no-link", "--controllers", (dir.path() / "c").string()});
  ASSERT_TRUE(r.exit_code.has_value());
  EXPECT_EQ(*r.exit_code, 2);
  EXPECT_EQ(r.err, "vireo-agent: --controllers: " + (dir.path() / "c" / "tilt.json").string() +
                       ": cannot read\n");
}

}  // namespace
}  // namespace vireo::testing

namespace vireo::testing {
namespace {

using namespace std::chrono_literals;
using Status = protocol::CommandOutcome::Status;

// One line per state: what a failed tracking check needs to be diagnosed.
std::string state_trace(const std::vector<protocol::TrackingState>& states) {
  std::string out;
  char line[160];
  for (const auto& st : states) {
    std::snprintf(line, sizeof line,
                  "t %.3f s frame %llu state %d u %.1f v %.1f zncc %.2f pan %.1f tilt %.1f %s\n",
                  st.stamp_ns * 1e-9, static_cast<unsigned long long>(st.frame_sequence), st.state,
                  st.u_px, st.v_px, st.match_score, st.pan_cmd, st.tilt_cmd, st.reason.c_str());
    out += line;
  }
  return out;
}

// The tracking loop over the link: selection on a thumbnail frame, its state, release.
TEST_F(Telemetry, TemplateSelectionTracksAndReleases) {
  // A hover with the ground mark at the image centre: wherever the first thumbnail falls, the
  // box below is on the mark (in the manual flight the roll doublet moves it after 1.5 s).
  start_sim("hover-static-target");
  auto command = [&](protocol::CommandKind k, std::vector<std::uint8_t> body) {
    auto r = gs_->command(k, std::move(body), 3s);
    EXPECT_TRUE(r.has_value());
    return r.value_or(protocol::CommandOutcome{});
  };
  // The operator looks at a tracking-camera thumbnail once the loop is running (its idle states
  // come in): before that a selection is rightly refused, "no frame of cam_track yet".
  const auto running = gs_->wait_tracking_state([](const auto&) { return true; }, 5s);
  ASSERT_TRUE(running.has_value()) << agent_->stderr_text();
  const std::uint64_t loop_frame = running->frame_sequence;
  ASSERT_EQ(command(CommandKind::set_thumbnails,
                    protocol::encode_struct(protocol::SetThumbnails{"cam_track", 320, 70, 10}))
                .status,
            Status::applied);
  std::optional<protocol::Thumbnail> seen;
  for (int k = 0; k < 250 && !seen; ++k) {
    std::this_thread::sleep_for(20ms);
    for (const auto& bytes : gs_->thumbnails()) {
      auto t = protocol::decode_thumbnail(bytes);
      if (t.ok() && t->info.camera == "cam_track" && t->info.frame_sequence >= loop_frame) {
        seen = *t;
      }
    }
  }
  ASSERT_TRUE(seen.has_value());
  protocol::SelectTemplate sel{
      "cam_track", seen->info.frame_sequence, seen->info.stamp_ns, -50, -50, 20, 20};
  auto r = command(CommandKind::select_template, protocol::encode_struct(sel));
  EXPECT_EQ(r.status, Status::rejected);
  EXPECT_EQ(r.reason.rfind("select_template: ", 0), 0u) << r.reason;
  // A box around the mark (about 25 px across at the start), not much background.
  sel.x_px = 301;
  sel.y_px = 220;
  sel.width_px = 36;
  sel.height_px = 36;
  sel.camera = "cam_omni";
  r = command(CommandKind::select_template, protocol::encode_struct(sel));
  EXPECT_EQ(r.reason, "select_template: camera 'cam_omni' is not the tracking camera (cam_track)");
  sel.camera = "cam_track";
  r = command(CommandKind::select_template, protocol::encode_struct(sel));
  ASSERT_EQ(r.status, Status::applied) << r.reason;
  EXPECT_TRUE(agent_->wait_for_stderr("template selected on cam_track", 1s));
  // Tracking states with the template's evidence and the controllers' rule strengths come back.
  // Whether the closed loop then keeps the mark is the agent's and closed-loop tests' part, in
  // lock-step: here the agent runs in real time on a CI machine shared with other tests, where
  // a starved loop's latency can shake the platform off the mark.
  const auto tracked = gs_->wait_tracking_state(
      [&](const auto& st) { return st.state == 1 && st.frame_sequence > sel.frame_sequence; }, 3s);
  ASSERT_TRUE(tracked.has_value()) << state_trace(gs_->tracking_states()) << "agent:\n"
                                   << agent_->stderr_text();
  EXPECT_GT(tracked->features, 5);
  EXPECT_GT(tracked->match_score, 0.7f);
  EXPECT_EQ(tracked->pan_rules.size(), 49u);
  EXPECT_NEAR(tracked->u_px, 319, 20);  // on the mark, not somewhere else
  EXPECT_NEAR(tracked->v_px, 238, 20);
  // Heading control on and off, then release; a second release has nothing to release.
  EXPECT_EQ(command(CommandKind::set_heading_control,
                    protocol::encode_struct(protocol::SetHeadingControl{1}))
                .status,
            Status::applied);
  EXPECT_EQ(command(CommandKind::set_heading_control,
                    protocol::encode_struct(protocol::SetHeadingControl{2}))
                .reason,
            "set_heading_control: malformed body");
  EXPECT_EQ(command(CommandKind::release_template, {}).status, Status::applied);
  const std::uint64_t released_after = gs_->tracking_states().back().frame_sequence;
  EXPECT_EQ(command(CommandKind::release_template, {}).reason, "release_template: no template");
  // The loop's next states are idle.
  const auto after = gs_->wait_tracking_state(
      [&](const auto& st) { return st.frame_sequence > released_after + 1; }, 3s);
  ASSERT_TRUE(after.has_value());
  EXPECT_EQ(after->state, 0) << after->reason;  // idle
}

// --speed max with a scripted selection is deterministic, closed loop included.
TEST(VireoAgentTracking, ScriptedSelectionAtMaxSpeedGivesTheSameCsvTwice) {
  TempDir dir;
  std::string csv[2];
  for (int run = 0; run < 2; ++run) {
    const auto out = dir.path() / ("run" + std::to_string(run));
    auto r = run_agent(
        {"--no-link", "--source", "sim", "--scenario", "manual", "--speed", "max", "--duration",
         "4", "--estimates", out.string(), "--select", "cam_track:301,220,36,36@0.5"},
        60s);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("--select: template taken at 0.5"), std::string::npos) << r.err;
    csv[run] = read_text(out / "tracking.csv");
  }
  EXPECT_EQ(csv[0], csv[1]);
  // One row per tracking-camera frame (30 Hz for 4 s), idle before 0.5 s, tracking after.
  std::istringstream lines(csv[0]);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line.rfind("timestamp_ns,u_px,v_px,err_u_px,err_v_px,valid,pan_cmd,tilt_cmd,"
                       "heading_cmd_rad",
                       0),
            0u);
  int rows = 0, tracking = 0;
  while (std::getline(lines, line)) {
    ++rows;
    tracking += line.find(",tracking,") != std::string::npos;
  }
  EXPECT_GE(rows, 110);
  EXPECT_LE(rows, 121);
  EXPECT_GE(tracking, rows * 8 / 10);
}

// @0 selects on the first frame: the servoing must start from the platform's commands then
// (the scenario's tilt), not from mid-range, or the mark leaves the picture at once.
TEST(VireoAgentTracking, ScriptedSelectionOnTheFirstFrameKeepsTheTarget) {
  TempDir dir;
  const auto out = dir.path() / "at0";
  auto r = run_agent(
      {"--no-link", "--source", "sim", "--scenario", "manual", "--speed", "max", "--duration", "3",
       "--estimates", out.string(), "--select", "cam_track:301,220,36,36@0"},
      60s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(read_text(out / "tracking.csv"));
  std::string line;
  std::getline(lines, line);
  int rows = 0, tracking = 0;
  while (std::getline(lines, line)) {
    ++rows;
    tracking += line.find(",tracking,") != std::string::npos;
  }
  EXPECT_GE(rows, 80);
  EXPECT_EQ(tracking, rows) << "lost the mark after a selection on the first frame";
}

TEST(VireoAgentTracking, SelectOnACameraTheSourceLacksStopsIt) {
  auto r = run_agent({"--no-link", "--source", "sim", "--select", "cam_x:1,2,30,40@0"}, 30s);
  ASSERT_TRUE(r.exit_code.has_value());
  EXPECT_EQ(*r.exit_code, 2);
  EXPECT_NE(r.err.find("vireo-agent: --select: camera 'cam_x' is not in the source (cam_omni, "
                       "cam_left, cam_right, cam_track)"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace vireo::testing
