// Issue 16 against the real vireo-agent: fetching the running controller file, and probation:
// a good change is kept after its window, a pan controller with its output sign flipped is rolled
// back by the agent within its window (and the target kept or re-acquired), and a probation whose
// ground station falls silent is rolled back.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "agent/live_agent.h"
#include "control/controller_set.h"
#include "protocol/codec.h"
#include "protocol/controller_file.h"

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

std::string pan_file() {
  return read_text(std::filesystem::path(VIREO_CONTROLLERS_DIR) / "pan.json");
}

// The shipped pan controller as version `version`, changed by `edit`.
template <class F>
std::string pan_version(std::uint64_t version, F edit) {
  auto j = nlohmann::json::parse(pan_file());
  j["version"] = version;
  edit(j);
  return j.dump(2);
}

// Its output sign flipped: every N term of the table becomes P and the other way round.
void flip_sign(nlohmann::json& j) {
  for (auto& row : j["table"]["cells"]) {
    std::string cells = row.get<std::string>();
    for (char& c : cells) c = c == 'N' ? 'P' : c == 'P' ? 'N' : c;
    row = cells;
  }
}

std::uint64_t running(const protocol::AgentHealth& h, const std::string& slot) {
  for (const auto& c : h.controllers) {
    if (c.slot == slot) return c.version;
  }
  return 0;
}

class Probation : public LiveAgent {
 protected:
  void start_sim(const std::string& scenario, std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"--source", "sim", "--scenario", scenario, "--no-log"};
    args.insert(args.end(), extra.begin(), extra.end());
    start(args);
    ASSERT_TRUE(gs_->wait_connected(5s)) << agent_->stderr_text();
    ASSERT_TRUE(gs_->wait_health(
        0, [](const auto& h) { return !h.cameras.empty(); }, 10s));
  }
  std::optional<protocol::CommandOutcome> set_controller(const std::string& slot,
                                                         const std::string& json, float probation_s,
                                                         float max_error_rms_px = 120) {
    const auto id = gs_->send_transfer(ContentKind::controller_json,
                                       std::vector<std::uint8_t>(json.begin(), json.end()));
    const auto sha = control::sha256(json);
    protocol::SetController c;
    c.slot = slot;
    c.transfer_id = id;
    c.sha256.assign(sha.begin(), sha.end());
    c.probation_s = probation_s;
    c.max_error_rms_px = max_error_rms_px;
    return gs_->command(CommandKind::set_controller, protocol::encode_struct(c), 3s);
  }
  std::optional<protocol::CommandOutcome> get_controller(const std::string& slot,
                                                         std::uint64_t version) {
    return gs_->command(CommandKind::get_controller,
                        protocol::encode_struct(protocol::GetController{slot, version}), 3s);
  }
  // The controller files received from `from` on, decoded; waits up to 2 s for one more.
  std::vector<protocol::ControllerFile> files_after(std::size_t from) {
    for (int k = 0; k < 200 && gs_->controller_files().size() <= from; ++k) {
      std::this_thread::sleep_for(10ms);
    }
    std::vector<protocol::ControllerFile> out;
    const auto all = gs_->controller_files();
    for (std::size_t k = from; k < all.size(); ++k) {
      auto f = protocol::decode_controller_file(all[k]);
      EXPECT_TRUE(f.ok()) << f.error();
      if (f.ok()) out.push_back(std::move(*f));
    }
    return out;
  }
};

TEST_F(Probation, TheAgentSendsTheExactFileOfAnyVersionItHolds) {
  start_sim("hover-static-target");
  auto r = get_controller("pan", 0);
  ASSERT_TRUE(r.has_value());
  ASSERT_EQ(r->status, Status::applied) << r->reason;
  auto files = files_after(0);
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files[0].info.slot, "pan");
  EXPECT_EQ(files[0].info.version, 1u);
  EXPECT_EQ(files[0].info.running, 1);
  EXPECT_EQ(files[0].text, pan_file());  // byte for byte what flies
  const auto sha = control::sha256(pan_file());
  EXPECT_EQ(files[0].info.sha256, std::vector<std::uint8_t>(sha.begin(), sha.end()));

  // A new version (no probation: kept at once); then version 1 is still there, not running.
  const std::string v2 = pan_version(2, [](auto& j) { j["outputs"][0]["layout"]["sector"] = 0.4; });
  ASSERT_EQ(set_controller("pan", v2, 0)->status, Status::applied);
  ASSERT_EQ(get_controller("pan", 1)->status, Status::applied);
  ASSERT_EQ(get_controller("pan", 0)->status, Status::applied);
  files = files_after(1);
  for (int k = 0; k < 100 && files.size() < 2; ++k) files = files_after(1);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].info.version, 1u);
  EXPECT_EQ(files[0].info.running, 0);
  EXPECT_EQ(files[0].text, pan_file());
  EXPECT_EQ(files[1].info.version, 2u);
  EXPECT_EQ(files[1].info.running, 1);
  EXPECT_EQ(files[1].text, v2);
  EXPECT_EQ(files[1].info.held,
            (std::vector<protocol::HeldVersion>{{1}, {2}}));  // what a history list shows

  r = get_controller("pan", 9);
  EXPECT_EQ(r->reason, "get_controller: pan holds no version 9 (holds 1, 2)");
  r = get_controller("roll", 0);
  EXPECT_EQ(r->reason, "get_controller: unknown slot 'roll' (pan, tilt or heading)");
  EXPECT_TRUE(gs_->probation_statuses().empty());  // a zero window is no probation
}

TEST_F(Probation, OutOfRangeLimitsAreRefusedAndNothingChanges) {
  start_sim("hover-static-target");
  const std::string v2 = pan_version(2, [](auto&) {});
  auto r = set_controller("pan", v2, 601);
  EXPECT_EQ(r->reason, "set_controller: probation_s 601.000000 outside 0..600");
  r = set_controller("pan", v2, 5, -1);
  EXPECT_EQ(r->reason, "set_controller: max_error_rms_px -1.000000 is not >= 0");
  auto h = gs_->wait_health(
      link::steady_now_ns(), [](const auto&) { return true; }, 3s);
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(running(*h, "pan"), 1u);
}

TEST_F(Probation, AGoodChangeIsKeptAndASignFlipIsRolledBackWithinItsWindow) {
  // Lock-step (--speed max): every frame is tracked and ticked in turn, so whether the target
  // survives the runaway depends on the agent's probation alone, not on how loaded the machine
  // is (in real time a starved loop drops frames and the target moves further between ticks).
  start_sim("hover-static-target", {"--speed", "max", "--select", "cam_track:301,220,36,36@0.5"});
  ASSERT_TRUE(gs_->wait_tracking_state([](const auto& s) { return s.state == 1; }, 10s))
      << agent_->stderr_text();

  // A wider output sector, on a 3 s probation: kept, and tracking goes on.
  const std::string v2 = pan_version(2, [](auto& j) { j["outputs"][0]["layout"]["sector"] = 0.4; });
  auto r = set_controller("pan", v2, 3);
  ASSERT_EQ(r->status, Status::applied) << r->reason;
  auto kept = gs_->wait_probation([](const auto& s) { return s.version == 2 && s.state != 1; }, 8s);
  ASSERT_TRUE(kept.has_value()) << agent_->stderr_text();
  EXPECT_EQ(kept->state, 2) << kept->reason;  // kept
  EXPECT_EQ(kept->fallback_version, 1u);
  EXPECT_GT(kept->samples, 60u);  // ~3 s of 30 Hz tracking judged
  EXPECT_LT(kept->error_rms_px, 120);
  EXPECT_EQ(kept->reason.rfind("kept after 3.0 s, error RMS ", 0), 0u) << kept->reason;
  auto h = gs_->wait_health(
      link::steady_now_ns(), [](const auto&) { return true; }, 3s);
  EXPECT_EQ(running(*h, "pan"), 2u);
  const std::uint64_t after_keep = gs_->tracking_states().back().frame_sequence;
  ASSERT_TRUE(gs_->wait_tracking_state(
      [&](const auto& s) { return s.state == 1 && s.frame_sequence > after_keep + 15; }, 3s));

  // The sign flipped, on a 10 s probation: the agent rolls back to version 2 by itself.
  const std::int64_t applied_ns = link::steady_now_ns();
  r = set_controller("pan", pan_version(3, flip_sign), 10);
  ASSERT_EQ(r->status, Status::applied) << r->reason;
  auto verdict =
      gs_->wait_probation([](const auto& s) { return s.version == 3 && s.state != 1; }, 12s);
  ASSERT_TRUE(verdict.has_value()) << agent_->stderr_text();
  const double decided_s = static_cast<double>(link::steady_now_ns() - applied_ns) * 1e-9;
  EXPECT_EQ(verdict->state, 3) << verdict->reason;  // rolled back
  EXPECT_EQ(verdict->fallback_version, 2u);
  EXPECT_LT(decided_s, 10.0);
  EXPECT_TRUE(
      agent_->wait_for_stderr("controller pan: version 3 rolled back to 2 on probation: ", 1s))
      << agent_->stderr_text();
  h = gs_->wait_health(
      link::steady_now_ns(), [](const auto&) { return true; }, 3s);
  EXPECT_EQ(running(*h, "pan"), 2u);
  // The target is kept or re-acquired: tracked again within 5 s of the rollback.
  const std::uint64_t at_rollback = gs_->tracking_states().back().frame_sequence;
  EXPECT_TRUE(gs_->wait_tracking_state(
      [&](const auto& s) { return s.state == 1 && s.frame_sequence > at_rollback + 5; }, 5s))
      << "rolled back: " << verdict->reason;
  std::printf("sign flip rolled back %.2f s after apply: %s\n", decided_s, verdict->reason.c_str());
}

TEST_F(Probation, AGroundStationFallingSilentRollsBack) {
  start_sim("hover-static-target");
  const std::string v2 = pan_version(2, [](auto&) {});
  ASSERT_EQ(set_controller("pan", v2, 30)->status, Status::applied);
  ASSERT_TRUE(gs_->wait_probation([](const auto& s) { return s.state == 1; }, 2s));
  gs_->stop();
  EXPECT_TRUE(agent_->wait_for_stderr(
      "controller pan: version 2 rolled back to 1 on probation: link to the ground station lost",
      15s))
      << agent_->stderr_text();
}

}  // namespace
}  // namespace vireo::testing
