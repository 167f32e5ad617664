// Issue 14: a lossy-link soak through the real vireo-agent and the real link library. A UDP
// proxy between the test ground station and the agent drops, duplicates and reorders 20 % of the
// datagrams each way for about 2.5 minutes while thumbnails stream, templates are selected and
// released, and controllers are installed and rolled back. Every command must be applied once or
// reported failed, every thumbnail that arrives must be whole, the agent's memory must stay flat,
// and both ends must stay up and the agent stop cleanly on SIGTERM.
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "agent/live_agent.h"
#include "agent/lossy_proxy.h"
#include "control/controller_set.h"
#include "protocol/codec.h"
#include "protocol/thumbnail.h"

namespace vireo::testing {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using Status = protocol::CommandOutcome::Status;
using protocol::CommandKind;
using protocol::ContentKind;

// 150 s by default: two disjoint minutes for the memory comparison, and the whole test (agent
// start, soak, shutdown) well inside its ctest TIMEOUT on a loaded 2-core machine.
// VIREO_SOAK_SECONDS shortens it for a quick local look; the memory windows shrink with it.
std::chrono::seconds soak_length() {
  if (const char* s = std::getenv("VIREO_SOAK_SECONDS")) return std::chrono::seconds(std::atoi(s));
  return 150s;
}

constexpr double kFault = 0.20;  // loss, duplication and reordering, each way
// A retried command gives up after 8 attempts (~11 s, RetryPolicy): wait a little longer.
constexpr auto kOutcomeWait = 15s;
// One install / select / release / rollback cycle at most this often.
constexpr auto kCyclePeriod = 2500ms;
constexpr std::uint64_t kHistory = 32;  // versions a controller slot keeps (ControllerSlot)
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;  // this test and the agent were built with ASan
#else
constexpr bool kAddressSanitizer = false;
#endif
// What the agent's peak RSS may grow by from the first minute to the last. Measured: +0.03 MiB
// (82.4 -> 82.5 MiB; flat over the last 100 s). Without the full controller histories it was
// +1.6 MiB, their ~50 KB a version filling up; a thumbnail (10 KB) kept per frame would be
// +6 MiB a minute. 4 MiB leaves room for a starved agent's queues on a loaded machine.
constexpr std::uint64_t kRssGrowthBound = 4ull << 20;

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::uint8_t> digest(const std::string& text) {
  const auto sha = control::sha256(text);
  return {sha.begin(), sha.end()};
}

const protocol::ControllerStatus* slot_of(const protocol::AgentHealth& h, const std::string& name) {
  for (const auto& c : h.controllers) {
    if (c.slot == name) return &c;
  }
  return nullptr;
}

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// What a thumbnail transfer must be: a ThumbnailInfo and a whole JPEG of the size it states, the
// size the stream was set to (320 px wide, 4:3), of a rendered picture.
std::string thumbnail_problem(const std::vector<std::uint8_t>& bytes,
                              protocol::ThumbnailInfo* info_out) {
  auto t = protocol::decode_thumbnail(bytes);
  if (!t.ok()) return t.error();
  const auto& i = t->info;
  if (i.camera != "cam_omni" && i.camera != "cam_track") return "camera " + i.camera;
  if (i.width != 320 || i.height != 240 || i.full_width != 640 || i.full_height != 480) {
    return "size " + std::to_string(i.width) + "x" + std::to_string(i.height) + " of " +
           std::to_string(i.full_width) + "x" + std::to_string(i.full_height);
  }
  const auto& j = t->jpeg;
  if (j.size() < 4 || j[0] != 0xFF || j[1] != 0xD8 || j[j.size() - 2] != 0xFF ||
      j[j.size() - 1] != 0xD9) {
    return "JPEG without its start or end marker (" + std::to_string(j.size()) + " bytes)";
  }
  const cv::Mat image = cv::imdecode(j, cv::IMREAD_COLOR);
  if (image.cols != i.width || image.rows != i.height) {
    return "decodes to " + std::to_string(image.cols) + "x" + std::to_string(image.rows);
  }
  cv::Scalar mean, dev;
  cv::meanStdDev(image, mean, dev);
  if (dev[0] < 5.0) return "a blank picture";
  if (info_out) *info_out = i;
  return {};
}

struct RssSample {
  double t_s;  ///< since the soak started
  std::uint64_t bytes;
};

class LossySoak : public LiveAgent {
 protected:
  void start_through_proxy() {
    agent_ = std::make_unique<AgentProcess>(
        std::vector<std::string>{"--key", (dir_ / "link.key").string(), "--listen", "127.0.0.1:0",
                                 "--source", "sim", "--scenario", "hover-static-target"});
    port_ = agent_->wait_for_port();
    ASSERT_NE(port_, 0) << agent_->stderr_text();
    ProxyFaults f;
    f.loss = f.duplicate = f.reorder = kFault;
    f.seed = 14;
    proxy_ = std::make_unique<LossyProxy>(port_, f);
    gs_ = std::make_unique<GroundStation>(
        link::Endpoint(boost::asio::ip::make_address("127.0.0.1"), proxy_->port()), key_);
  }
  void TearDown() override {
    gs_.reset();
    proxy_.reset();
    LiveAgent::TearDown();
  }

  // Sends one command and files its outcome (thread-safe).
  std::optional<protocol::CommandOutcome> command(CommandKind kind,
                                                  std::vector<std::uint8_t> body) {
    auto r = gs_->command(kind, std::move(body), kOutcomeWait);
    std::lock_guard lock(mutex_);
    ++sent_;
    if (!r) {
      ++unreported_;
    } else {
      results_.push_back(*r);
    }
    return r;
  }
  // The newest health that arrived after now (the state once earlier commands settled).
  std::optional<protocol::AgentHealth> fresh_health() {
    return gs_->wait_health(
        link::steady_now_ns(), [](const auto&) { return true; }, 5s);
  }
  // Checks the thumbnails that arrived since the last call; remembers the newest cam_track one.
  void scan_thumbnails() {
    for (const auto& bytes : gs_->thumbnails(thumbs_seen_)) {
      ++thumbs_seen_;
      thumb_bytes_ += bytes.size();
      protocol::ThumbnailInfo info;
      const std::string why = thumbnail_problem(bytes, &info);
      if (!why.empty()) {
        if (thumb_problems_.size() < 10) thumb_problems_.push_back(why);
        continue;
      }
      ++thumbs_whole_;
      if (info.camera == "cam_track") {
        ++thumbs_track_;
        newest_track_ = info;
      }
    }
  }

  std::unique_ptr<LossyProxy> proxy_;
  std::mutex mutex_;
  std::size_t sent_ = 0, unreported_ = 0;
  std::vector<protocol::CommandOutcome> results_;
  std::size_t thumbs_seen_ = 0, thumbs_whole_ = 0, thumbs_track_ = 0, thumb_bytes_ = 0;
  std::vector<std::string> thumb_problems_;
  std::optional<protocol::ThumbnailInfo> newest_track_;
};

TEST_F(LossySoak, TwentyPercentLossDuplicationAndReorderingBothWays) {
  start_through_proxy();
  // Through the faults, the first contact takes a few round trips.
  ASSERT_TRUE(gs_->wait_connected(15s)) << agent_->stderr_text();
  ASSERT_TRUE(gs_->wait_health(
      0, [](const auto& h) { return !h.cameras.empty(); }, 20s))
      << agent_->stderr_text();
  ASSERT_TRUE(gs_->wait_tracking_state([](const auto&) { return true; }, 10s))
      << agent_->stderr_text();

  // Set-up without faults: the controller histories filled to their 32 versions, so the soak's
  // installs evict as many as they add and the agent's memory should be flat from the start
  // (filling them costs ~50 KB a version, ~5 MB in all, by design).
  proxy_->set_faulty(false);
  const std::string names[3] = {"pan", "tilt", "heading"};
  std::map<std::string, std::string> original;
  std::map<std::string, std::uint64_t> running, last_version, previous_install;
  std::map<std::string, int> installs;
  std::map<std::uint64_t, std::string> text_of_version[3];
  auto version_text = [&](int s, std::uint64_t v) {
    const std::string from = "\"version\": 1", to = "\"version\": " + std::to_string(v);
    std::string text = original[names[s]];
    text.replace(text.find(from), from.size(), to);
    return text_of_version[s][v] = text;
  };
  for (int s = 0; s < 3; ++s) {
    const std::string& slot = names[s];
    original[slot] = read_text(std::filesystem::path(VIREO_CONTROLLERS_DIR) / (slot + ".json"));
    text_of_version[s][1] = original[slot];
    for (std::uint64_t v = 2; v <= kHistory; ++v) {
      const std::string text = version_text(s, v);
      const auto id = gs_->send_transfer(ContentKind::controller_json, {text.begin(), text.end()});
      auto r = command(CommandKind::set_controller,
                       protocol::encode_struct(protocol::SetController{slot, id, digest(text)}));
      ASSERT_TRUE(r.has_value());
      ASSERT_EQ(r->status, Status::applied) << r->reason;
      ++installs[slot];
    }
    running[slot] = last_version[slot] = previous_install[slot] = kHistory;
  }
  proxy_->set_faulty(true);

  // Tracking-camera thumbnails, the ones a selection is made on (same size as the default omni).
  bool thumbnails_set = false;
  for (int k = 0; k < 5 && !thumbnails_set; ++k) {
    auto r = command(CommandKind::set_thumbnails,
                     protocol::encode_struct(protocol::SetThumbnails{"cam_track", 320, 70, 10}));
    ASSERT_TRUE(r.has_value());
    thumbnails_set =
        r->status == Status::applied || (r->status == Status::timed_out && fresh_health() &&
                                         gs_->last_health()->thumbnails.camera == "cam_track");
  }
  ASSERT_TRUE(thumbnails_set);

  const auto soak = soak_length();
  const auto t0 = Clock::now();
  const auto end = t0 + soak;
  const std::int64_t t0_ns = link::steady_now_ns();

  // Once a second: the agent's resident memory, and whether the ground station sees it alive.
  std::vector<RssSample> rss;
  std::atomic<int> not_alive{0}, alive_checks{0};
  std::atomic<bool> done{false};
  std::thread monitor([&] {
    while (!done) {
      rss.push_back({seconds_between(t0, Clock::now()), resident_bytes(agent_->pid())});
      const auto a = gs_->agent();
      ++alive_checks;
      if (!a || !a->alive) ++not_alive;
      std::this_thread::sleep_for(1s);
    }
  });
  // Commands in flight alongside the main sequence, so their retries and acks interleave.
  std::atomic<int> noise_sent{0};
  std::thread noise([&] {
    while (Clock::now() < end) {
      command(CommandKind::set_health_rate, protocol::encode_struct(protocol::SetHealthRate{10}));
      ++noise_sent;
      std::this_thread::sleep_for(700ms);
    }
  });

  // The main sequence, cycling through the slots: install a new version, select a template on
  // a fresh thumbnail, track, release, roll back to the slot's previous install (the last good
  // one; still in the history). The model is what should run.
  // A timed-out command's fate is read from the agent's health: versions are unique.
  auto running_now = [&](const std::string& slot) -> std::uint64_t {
    const auto h = fresh_health();
    const auto* c = h ? slot_of(*h, slot) : nullptr;
    return c ? c->version : 0;
  };
  int cycles = 0, selections = 0, tracked = 0, lost_files = 0;
  // A selection is made on a frame after the last release, so a tracking state from the
  // previous template cannot pass for this one's.
  std::uint64_t not_before_frame = 0;
  while (Clock::now() < end) {
    // Paced, so that the length of the soak, not the machine's speed, sets the work done.
    const auto next_cycle = Clock::now() + kCyclePeriod;
    const int s = cycles % 3;
    const std::string& slot = names[s];
    std::uint64_t installed = 0;
    for (int attempt = 0; attempt < 5; ++attempt) {
      const std::uint64_t v = ++last_version[slot];
      const std::string text = version_text(s, v);
      const auto id = gs_->send_transfer(ContentKind::controller_json, {text.begin(), text.end()});
      std::this_thread::sleep_for(100ms);  // the file's chunks ahead of the command, mostly
      auto r = command(CommandKind::set_controller,
                       protocol::encode_struct(protocol::SetController{slot, id, digest(text)}));
      if (!r) break;
      if (r->status == Status::rejected) {
        // A chunk of the file was lost: the operator sends it again, under a new version.
        if (r->reason.rfind("set_controller: no controller file", 0) == 0) ++lost_files;
        continue;
      }
      if (r->status == Status::applied || running_now(slot) == v) {
        running[slot] = installed = v;
        ++installs[slot];
        break;
      }
    }
    // Back to the install before this one (or, when this one failed, to the last install).
    const std::uint64_t rollback_to = previous_install[slot];
    if (installed) previous_install[slot] = installed;

    scan_thumbnails();
    for (int k = 0;
         k < 100 && (!newest_track_ || newest_track_->frame_sequence <= not_before_frame); ++k) {
      std::this_thread::sleep_for(30ms);
      scan_thumbnails();
    }
    if (newest_track_ && newest_track_->frame_sequence > not_before_frame) {
      const auto sel_frame = newest_track_->frame_sequence;
      // The ground mark is at the image centre in this hover (telemetry_test's box).
      const protocol::SelectTemplate sel{"cam_track", sel_frame, newest_track_->stamp_ns, 301, 220,
                                         36,          36};
      auto r = command(CommandKind::select_template, protocol::encode_struct(sel));
      if (r && r->status != Status::rejected) {
        ++selections;
        const auto st = gs_->wait_tracking_state(
            [&](const auto& st) { return st.state == 1 && st.frame_sequence > sel_frame; }, 3s);
        tracked += st.has_value();
        std::this_thread::sleep_for(300ms);
      }
      command(CommandKind::release_template, {});
      // States in flight at the release are a few frames (30 Hz) behind the newest received.
      const auto states = gs_->tracking_states();
      not_before_frame = std::max(sel_frame, states.empty() ? 0 : states.back().frame_sequence + 5);
    }

    auto r = command(CommandKind::rollback_controller,
                     protocol::encode_struct(protocol::RollbackController{slot, rollback_to}));
    if (r && (r->status == Status::applied ||
              (r->status == Status::timed_out && running_now(slot) == rollback_to))) {
      running[slot] = rollback_to;
    }
    ++cycles;
    std::this_thread::sleep_until(next_cycle);
  }
  noise.join();
  const double soak_s = seconds_between(t0, Clock::now());
  const std::int64_t soak_end_ns = link::steady_now_ns();
  scan_thumbnails();
  done = true;
  monitor.join();

  // Both ends up: the agent alive and still answering, then a clean stop on SIGTERM.
  const auto final_health = fresh_health();
  ASSERT_TRUE(final_health.has_value());
  EXPECT_FALSE(agent_->wait_exit(0ms).has_value()) << agent_->stderr_text();
  const auto gs_view = gs_->agent();
  ASSERT_TRUE(gs_view.has_value());
  agent_->send_signal(SIGTERM);
  const auto exit_code = agent_->wait_exit(15s);
  ASSERT_TRUE(exit_code.has_value()) << "the agent did not stop on SIGTERM";
  EXPECT_EQ(*exit_code, 0) << agent_->stderr_text();
  const std::string log = agent_->stderr_text();
  EXPECT_NE(log.find("stopping on SIGTERM"), std::string::npos);

  // --- Commands: applied once or reported failed, never applied twice. ---
  // The agent logs "applied command ID (kind)" once per application.
  std::map<std::uint64_t, int> applications;
  std::size_t application_lines = 0;
  for (const std::string& line : lines_of(log)) {
    if (auto id = number_after(line, "] applied command ")) {
      ++applications[*id];
      ++application_lines;
    }
  }
  std::size_t applied = 0, rejected = 0, timed_out = 0, timed_out_applied = 0;
  std::size_t rejected_lost_file = 0, rejected_other = 0;
  std::map<std::uint32_t, int> outcome_ids;
  std::map<std::string, int> reasons;
  std::map<std::string, std::array<int, 3>> by_kind;  // applied, rejected, timed out
  for (const auto& o : results_) {
    ++outcome_ids[o.command_id];
    ++by_kind[protocol::to_string(o.kind)][static_cast<int>(o.status)];
    const int n = applications.count(o.command_id) ? applications[o.command_id] : 0;
    switch (o.status) {
      case Status::applied:
        ++applied;
        EXPECT_EQ(n, 1) << "command " << o.command_id << " acked applied";
        break;
      case Status::rejected:
        ++rejected;
        ++reasons[o.reason.substr(0, 40)];
        EXPECT_EQ(n, 0) << "command " << o.command_id << " rejected: " << o.reason;
        // Under loss only a lost controller file (and a release after a refused selection)
        // may be refused; anything else is a bug the faults exposed.
        if (o.reason.rfind("set_controller: no controller file", 0) == 0) {
          ++rejected_lost_file;
        } else if (o.reason.rfind("select_template: ", 0) != 0 &&
                   o.reason != "release_template: no template") {
          ++rejected_other;
        }
        break;
      case Status::timed_out:
        ++timed_out;
        timed_out_applied += n;
        EXPECT_LE(n, 1) << "command " << o.command_id << " timed out";
        break;
    }
  }
  for (const auto& [id, n] : applications) {
    EXPECT_EQ(n, 1) << "command " << id << " applied " << n << " times";
    EXPECT_EQ(outcome_ids.count(static_cast<std::uint32_t>(id)), 1u)
        << "command " << id << " applied without an outcome here";
  }
  const auto link_outcomes = gs_->outcomes();
  std::map<std::uint32_t, int> reported;
  for (const auto& o : link_outcomes) ++reported[o.command_id];
  for (const auto& [id, n] : reported) EXPECT_EQ(n, 1) << "command " << id << " reported twice";

  std::printf("soak: %.1f s, %d cycles (pan/tilt/heading), 20 %% loss/dup/reorder both ways\n",
              soak_s, cycles);
  std::printf(
      "commands: sent %zu, applied %zu, rejected %zu (lost controller file %zu, other %zu), "
      "timed out %zu (of which applied %zu), no outcome %zu; agent applications logged %zu, "
      "AgentHealth.commands_applied %u\n",
      sent_, applied, rejected, rejected_lost_file, rejected_other, timed_out, timed_out_applied,
      unreported_, application_lines, final_health->commands_applied);
  for (const auto& [kind, n] : by_kind) {
    std::printf("  %-20s applied %3d, rejected %3d, timed out %d\n", kind.c_str(), n[0], n[1],
                n[2]);
  }
  for (const auto& [reason, n] : reasons) std::printf("  rejected %dx: %s...\n", n, reason.c_str());
  std::printf("tracking: %d selections applied, %d tracked; controller files lost %d\n", selections,
              tracked, lost_files);
  EXPECT_EQ(unreported_, 0u);
  EXPECT_EQ(results_.size(), sent_);
  EXPECT_EQ(link_outcomes.size(), results_.size());
  EXPECT_EQ(rejected_other, 0u);
  EXPECT_EQ(application_lines, applied + timed_out_applied);
  EXPECT_EQ(final_health->commands_applied, application_lines);
  // The faults cost retries, not commands: with 8 attempts a timeout is ~1e-3 likely.
  EXPECT_LE(timed_out, 3u);
  // A cycle every 2.5 s (more when retries take longer) and 1.3 noise commands per second.
  EXPECT_GE(cycles, soak_s / 7.5);
  EXPECT_GE(noise_sent.load(), soak_s / 3);
  EXPECT_GE(selections, cycles / 2);
  EXPECT_GE(tracked, selections / 2);

  // The controllers the agent runs are the model's: each slot's version and file, and one
  // history entry per install (never two for one command).
  for (int s = 0; s < 3; ++s) {
    const auto* c = slot_of(*final_health, names[s]);
    ASSERT_NE(c, nullptr) << names[s];
    std::printf("controller %s: %d installs, running version %llu (model %llu), history %d\n",
                names[s].c_str(), installs[names[s]], static_cast<unsigned long long>(c->version),
                static_cast<unsigned long long>(running[names[s]]), c->history);
    EXPECT_EQ(c->version, running[names[s]]) << names[s];
    EXPECT_EQ(c->sha256, digest(text_of_version[s][running[names[s]]])) << names[s];
    EXPECT_EQ(c->history, kHistory) << names[s];
    EXPECT_GE(installs[names[s]], static_cast<int>(kHistory - 1) + 3) << names[s];
  }

  // --- Thumbnails: every one that arrived is whole. ---
  std::printf(
      "thumbnails: %zu arrived, %zu whole (%zu of cam_track), %.1f per second, %.0f "
      "bytes each on average\n",
      thumbs_seen_, thumbs_whole_, thumbs_track_, static_cast<double>(thumbs_seen_) / soak_s,
      static_cast<double>(thumb_bytes_) / std::max<std::size_t>(thumbs_seen_, 1));
  for (const auto& p : thumb_problems_) std::printf("  torn thumbnail: %s\n", p.c_str());
  EXPECT_EQ(thumbs_whole_, thumbs_seen_);
  EXPECT_GE(static_cast<double>(thumbs_whole_), soak_s / 7.5);

  // --- Memory: the last minute's peak within a bound of the first minute's. ---
  const double window = std::min(60.0, soak_s / 2.5);
  std::uint64_t first_max = 0, last_max = 0, first_min = ~0ull, last_min = ~0ull;
  for (const RssSample& r : rss) {
    if (r.t_s < window) {
      first_max = std::max(first_max, r.bytes);
      first_min = std::min(first_min, r.bytes);
    }
    if (r.t_s >= soak_s - window) {
      last_max = std::max(last_max, r.bytes);
      last_min = std::min(last_min, r.bytes);
    }
  }
  const double mib = 1024.0 * 1024.0;
  std::printf(
      "agent RSS (%zu samples, %.0f s windows): first %.1f..%.1f MiB, last %.1f..%.1f MiB, "
      "growth of the peak %+.2f MiB (bound %.0f MiB)\n",
      rss.size(), window, first_min / mib, first_max / mib, last_min / mib, last_max / mib,
      (static_cast<double>(last_max) - static_cast<double>(first_max)) / mib,
      kRssGrowthBound / mib);
  std::printf("agent RSS every 10 s (MiB):");
  for (std::size_t k = 0; k < rss.size(); k += 10) std::printf(" %.1f", rss[k].bytes / mib);
  std::printf("\n");
  ASSERT_GT(first_max, 0u);
  ASSERT_GT(last_max, 0u);
  if (kAddressSanitizer) {
    // ASan's quarantine holds freed memory back (RSS swung by +-30 MiB here, measured), so RSS
    // says nothing about leaks there; LeakSanitizer does, at the agent's exit: a leak makes the
    // exit code non-zero, which the SIGTERM check above asserts is 0.
    std::printf("RSS bound not applied under AddressSanitizer (LeakSanitizer checks at exit)\n");
  } else {
    EXPECT_LE(last_max, first_max + kRssGrowthBound);
  }

  // --- Liveness: the agent's health kept coming, the link never lost it. ---
  const auto health = gs_->health();
  std::size_t in_soak = 0;
  std::int64_t previous = t0_ns, max_gap = 0;
  for (const auto& h : health) {
    if (h.arrived_ns < t0_ns || h.arrived_ns > soak_end_ns) continue;
    ++in_soak;
    max_gap = std::max(max_gap, h.arrived_ns - previous);
    previous = h.arrived_ns;
  }
  max_gap = std::max(max_gap, soak_end_ns - previous);
  std::printf(
      "AgentHealth: %zu in the soak (%.1f Hz), longest gap %.0f ms; GS saw the agent "
      "alive at %d of %d checks\n",
      in_soak, static_cast<double>(in_soak) / soak_s, max_gap / 1e6,
      alive_checks.load() - not_alive.load(), alive_checks.load());
  EXPECT_GE(static_cast<double>(in_soak) / soak_s, 6.0);  // 10 Hz, 80 % delivered
  EXPECT_LT(max_gap, 2'000'000'000);  // the link's peer_timeout: never reported lost
  EXPECT_EQ(not_alive.load(), 0);

  // --- The faults were real, at both ends. ---
  const auto up = proxy_->to_agent(), down = proxy_->to_ground();
  for (const auto& [name, d] : {std::pair{"GS->agent", up}, std::pair{"agent->GS", down}}) {
    std::printf(
        "proxy %s: %llu datagrams, dropped %llu, duplicated %llu, held %llu (reordered "
        "%llu), sent on %llu\n",
        name, static_cast<unsigned long long>(d.received),
        static_cast<unsigned long long>(d.dropped), static_cast<unsigned long long>(d.duplicated),
        static_cast<unsigned long long>(d.held), static_cast<unsigned long long>(d.overtaken),
        static_cast<unsigned long long>(d.sent));
    // Each fraction within 4 standard deviations of 20 % for its number of draws. Duplication
    // and holding are decided for the datagrams not dropped.
    const double n = static_cast<double>(d.received), kept = n - static_cast<double>(d.dropped);
    const auto tolerance = [](double draws) {
      return 4 * std::sqrt(kFault * (1 - kFault) / draws);
    };
    EXPECT_NEAR(static_cast<double>(d.dropped) / n, kFault, tolerance(n)) << name;
    EXPECT_NEAR(static_cast<double>(d.duplicated) / kept, kFault, tolerance(kept)) << name;
    EXPECT_NEAR(static_cast<double>(d.held) / kept, kFault, tolerance(kept)) << name;
    EXPECT_GT(d.overtaken, d.held / 4) << name;
  }
  const auto& agent_saw = final_health->link;
  const auto& gs_saw = gs_view->stats.counters;
  std::printf(
      "agent saw from GS: received %llu, lost %llu, duplicated %llu, reordered %llu; "
      "GS saw from agent: received %llu, lost %llu, duplicated %llu, reordered %llu\n",
      static_cast<unsigned long long>(agent_saw.received),
      static_cast<unsigned long long>(agent_saw.lost),
      static_cast<unsigned long long>(agent_saw.duplicated),
      static_cast<unsigned long long>(agent_saw.reordered),
      static_cast<unsigned long long>(gs_saw.received),
      static_cast<unsigned long long>(gs_saw.lost),
      static_cast<unsigned long long>(gs_saw.duplicated),
      static_cast<unsigned long long>(gs_saw.reordered));
  for (const auto* c : {&agent_saw, &gs_saw}) {
    EXPECT_GT(c->lost, c->received / 10);
    EXPECT_GT(c->duplicated, c->received / 10);
    EXPECT_GT(c->reordered, c->received / 20);
  }
}

}  // namespace
}  // namespace vireo::testing
