// The servoing tick: signs, clamping at the platform's limits, hold on target loss without jumps,
// heading control on the operator's switch and by hand-over, the yaw feed-forward, and live
// controller swaps.
#include "control/servoing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace vireo::control {
namespace {

std::string read_text(const std::string& name) {
  std::ifstream in(std::string(VIREO_CONTROLLERS_DIR) + "/" + name);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::unique_ptr<ControllerSet> defaults() {
  std::map<std::string, std::string> texts;
  for (auto name : kSlotNames) texts[std::string(name)] = read_text(std::string(name) + ".json");
  auto set = ControllerSet::create(texts);
  EXPECT_TRUE(set.ok()) << set.error();
  return std::move(*set);
}

using Px = std::pair<double, double>;

TEST(Servoing, TargetRightAndBelowMovesThePlatformRightAndDown) {
  auto set = defaults();
  Servoing s(*set, {}, 127.5, 150);
  const ServoTick t = s.tick(Px{320 + 100, 240 + 80}, 0.0);
  EXPECT_TRUE(t.target);
  EXPECT_DOUBLE_EQ(t.err_u_px, 100);
  EXPECT_DOUBLE_EQ(t.err_v_px, 80);
  EXPECT_DOUBLE_EQ(t.derr_u_px, 0);  // no history yet: no derivative kick
  EXPECT_GT(t.pan_move_cnt, 0);
  EXPECT_GT(t.tilt_move_cnt, 0);
  EXPECT_DOUBLE_EQ(t.pan_cmd, 127.5 + t.pan_move_cnt);
  EXPECT_DOUBLE_EQ(t.tilt_cmd, 150 + t.tilt_move_cnt);
  EXPECT_FALSE(t.heading_engaged);
  EXPECT_FALSE(t.heading_cmd_rad.has_value());
  // Mirror image: left and up move the other way by the same amount (the defaults are odd).
  Servoing m(*set, {}, 127.5, 150);
  const ServoTick u = m.tick(Px{320 - 100, 240 - 80}, 0.0);
  EXPECT_NEAR(u.pan_move_cnt, -t.pan_move_cnt, 1e-9);
  EXPECT_NEAR(u.tilt_move_cnt, -t.tilt_move_cnt, 1e-9);
  // A centred target leaves the platform where it is.
  Servoing c(*set, {}, 127.5, 150);
  const ServoTick z = c.tick(Px{320, 240}, 0.0);
  EXPECT_NEAR(z.pan_move_cnt, 0, 1e-9);
  EXPECT_NEAR(z.tilt_move_cnt, 0, 1e-9);
}

TEST(Servoing, DerivativeIsTheChangeSinceTheLastFrameWithATarget) {
  auto set = defaults();
  Servoing s(*set, {}, 127.5, 150);
  s.tick(Px{340, 250}, 0);
  const ServoTick t = s.tick(Px{350, 245}, 0);
  EXPECT_DOUBLE_EQ(t.derr_u_px, 10);
  EXPECT_DOUBLE_EQ(t.derr_v_px, -5);
}

// The frame was taken with the platform at (125, 156) while the loop has already commanded
// (130, 160): the target seen right of and below the centre by exactly the shift those commands
// will make is where the platform is already going, and nothing more is commanded.
TEST(Servoing, CommandsTheFrameDoesNotShowYetAreTakenOffTheError) {
  auto set = defaults();
  const ServoConfig cfg;
  const double tilt_rad = cfg.tilt_min_rad + 156 * cfg.tilt_rad_per_cnt;  // 43.4 deg down
  EXPECT_NEAR(tilt_rad * 180 / 3.14159265358979323846, 43.41, 0.01);
  const double du_px = 5 * cfg.pan_px_per_cnt * std::cos(tilt_rad);  // 30.7 px
  const double dv_px = 4 * cfg.tilt_px_per_cnt;                      // 22.6 px
  Servoing s(*set, cfg, 130, 160);
  const ServoTick t = s.tick(Px{320 + du_px, 240 + dv_px}, 0, Px{125, 156});
  EXPECT_NEAR(t.unseen_u_px, -du_px, 1e-9);
  EXPECT_NEAR(t.unseen_v_px, -dv_px, 1e-9);
  EXPECT_NEAR(t.err_u_px, 0, 1e-9);
  EXPECT_NEAR(t.err_v_px, 0, 1e-9);
  EXPECT_NEAR(t.pan_move_cnt, 0, 1e-9);
  EXPECT_NEAR(t.tilt_move_cnt, 0, 1e-9);
  // The derivative is the image's motion, not the jump of the unseen shift.
  const ServoTick n = s.tick(Px{322 + du_px, 239 + dv_px}, 0, Px{130, 160});
  EXPECT_DOUBLE_EQ(n.unseen_u_px, 0);
  EXPECT_NEAR(n.derr_u_px, 2, 1e-9);
  EXPECT_NEAR(n.derr_v_px, -1, 1e-9);
  // Without the report the same frame is acted on as it is seen.
  Servoing late(*set, cfg, 130, 160);
  const ServoTick a = late.tick(Px{320 + du_px, 240 + dv_px}, 0);
  EXPECT_GT(a.pan_move_cnt, 0.5);
  EXPECT_GT(a.tilt_move_cnt, 0.5);
  // Reported commands equal to the last ones (the lock-step case) change nothing.
  Servoing lock(*set, cfg, 130, 160);
  const ServoTick b = lock.tick(Px{320 + du_px, 240 + dv_px}, 0, Px{130, 160});
  EXPECT_DOUBLE_EQ(b.err_u_px, a.err_u_px);
  EXPECT_DOUBLE_EQ(b.pan_move_cnt, a.pan_move_cnt);
  EXPECT_DOUBLE_EQ(b.tilt_move_cnt, a.tilt_move_cnt);
}

TEST(Servoing, LostTargetHoldsEverythingAndRestartsTheDerivative) {
  auto set = defaults();
  ServoConfig cfg;
  cfg.heading_enabled = true;
  Servoing s(*set, cfg, 127.5, 150);
  const ServoTick a = s.tick(Px{500, 300}, 0.2);
  ASSERT_TRUE(a.heading_cmd_rad.has_value());
  for (int k = 0; k < 30; ++k) {
    const ServoTick held = s.tick(std::nullopt, 0.3 + 0.01 * k);
    EXPECT_FALSE(held.target);
    EXPECT_DOUBLE_EQ(held.pan_cmd, a.pan_cmd);
    EXPECT_DOUBLE_EQ(held.tilt_cmd, a.tilt_cmd);
    EXPECT_DOUBLE_EQ(held.pan_move_cnt, 0);
    ASSERT_TRUE(held.heading_cmd_rad.has_value());
    EXPECT_DOUBLE_EQ(*held.heading_cmd_rad, *a.heading_cmd_rad);  // no drift while lost
  }
  const ServoTick back = s.tick(Px{100, 100}, 0.3);
  EXPECT_DOUBLE_EQ(back.derr_u_px, 0);
  EXPECT_DOUBLE_EQ(back.derr_v_px, 0);
}

TEST(Servoing, CommandsStayInsideThePlatformLimits) {
  auto set = defaults();
  ServoConfig cfg;
  cfg.pan_min_cmd = 20;
  cfg.pan_max_cmd = 235;
  cfg.tilt_min_cmd = 100;
  cfg.tilt_max_cmd = 200;
  Servoing s(*set, cfg, 230, 195);
  for (int k = 0; k < 50; ++k) {
    const ServoTick t = s.tick(Px{639, 479}, 0);
    EXPECT_LE(t.pan_cmd, 235);
    EXPECT_LE(t.tilt_cmd, 200);
  }
  EXPECT_DOUBLE_EQ(s.pan_cmd(), 235);
  EXPECT_DOUBLE_EQ(s.tilt_cmd(), 200);
  for (int k = 0; k < 100; ++k) s.tick(Px{0, 0}, 0);
  EXPECT_DOUBLE_EQ(s.pan_cmd(), 20);
  EXPECT_DOUBLE_EQ(s.tilt_cmd(), 100);
}

TEST(Servoing, HeadingTakesOverFarOffCentreAndHandsBackNearTheCentre) {
  auto set = defaults();
  Servoing s(*set, {}, 254, 150);  // heading switched off by the operator
  const ServoTick t = s.tick(Px{600, 240}, 1.0);
  EXPECT_DOUBLE_EQ(t.pan_cmd, 255);
  EXPECT_TRUE(t.heading_by_pan_limit);
  EXPECT_TRUE(t.heading_engaged);
  // The bearing from the nose: the image error plus the pan's 90° (127.5 counts) off centre.
  EXPECT_NEAR(t.bearing_u_px, 280 + 127.5 * 8.45, 1e-9);
  EXPECT_GT(t.heading_change_rad, 0.25);  // the target is far right: turn right, hard
  ASSERT_TRUE(t.heading_cmd_rad.has_value());
  EXPECT_NEAR(*t.heading_cmd_rad, 1.0 + t.heading_change_rad, 1e-12);
  // The vehicle turns right 0.05 rad per frame: the pan comes back (feed-forward and the error),
  // the hand-over holds the yaw until the pan is within 20° of centre, then lets go.
  double yaw = 1.0;
  int released_at = -1;
  for (int k = 1; k < 60 && released_at < 0; ++k) {
    yaw += 0.05;
    const ServoTick u = s.tick(Px{320, 240}, yaw);
    const double off_deg = (u.pan_cmd - 127.5) * 180 / 255;
    if (!u.heading_engaged) {
      released_at = k;
      EXPECT_LT(off_deg, 20);
      EXPECT_FALSE(u.heading_cmd_rad.has_value());
    } else {
      EXPECT_GE(off_deg, 20 - 0.05 * 180 / M_PI) << k;
    }
  }
  EXPECT_GT(released_at, 0);
}

// The raw feed-forward (no low-pass, no dead band): exactly the heading change.
ServoConfig raw_feedforward() {
  ServoConfig c;
  c.yaw_ff_lowpass_frames = 0;
  c.yaw_ff_deadband_rad = 0;
  return c;
}

TEST(Servoing, VehicleTurnIsTakenOffThePan) {
  auto set = defaults();
  Servoing s(*set, raw_feedforward(), 127.5, 150);
  s.tick(Px{320, 240}, 0.0);
  // The vehicle turned 0.1 rad right with the target centred: the pan turns 0.1 rad left.
  const ServoTick t = s.tick(Px{320, 240}, 0.1);
  EXPECT_NEAR(t.yaw_ff_cnt, -0.1 * 255 / M_PI, 1e-9);
  EXPECT_NEAR(t.pan_cmd, 127.5 - 0.1 * 255 / M_PI, 1e-9);
  // Across +-pi the short way.
  Servoing w(*set, raw_feedforward(), 127.5, 150);
  w.tick(Px{320, 240}, M_PI - 0.05);
  EXPECT_NEAR(w.tick(Px{320, 240}, -M_PI + 0.05).yaw_ff_cnt, -0.1 * 255 / M_PI, 1e-9);
  // Switched off: nothing.
  ServoConfig off;
  off.yaw_feedforward = false;
  Servoing n(*set, off, 127.5, 150);
  n.tick(Px{320, 240}, 0.0);
  EXPECT_DOUBLE_EQ(n.tick(Px{320, 240}, 0.1).pan_cmd, 127.5);
}

// The onboard heading's noise (0.2° white per sample, the simulator's) is not fed into the pan;
// a steady 60°/s turn is, at its rate less the 0.003 rad/frame dead band, across +-pi too.
TEST(Servoing, YawFeedForwardIgnoresHeadingNoiseAndFollowsASteadyTurn) {
  auto set = defaults();
  Servoing s(*set, {}, 127.5, 150);
  std::uint64_t x = 12345;
  auto gauss = [&x] {  // Box-Muller over a small LCG: deterministic
    auto u = [&x] {
      x = x * 6364136223846793005ULL + 1442695040888963407ULL;
      return ((x >> 11) + 0.5) / 9007199254740992.0;
    };
    return std::sqrt(-2 * std::log(u())) * std::cos(2 * M_PI * u());
  };
  const double sigma = 0.2 * M_PI / 180;
  int fed = 0;
  for (int k = 0; k < 300; ++k) {
    const ServoTick t = s.tick(Px{320, 240}, 0.3 + sigma * gauss());
    if (std::abs(t.yaw_ff_cnt) > 1e-3) ++fed;
  }
  EXPECT_LE(fed, 15);  // raw, every frame: 0.4 counts RMS of noise
  EXPECT_NEAR(s.pan_cmd(), 127.5, 0.5);
  // 60°/s at 30 Hz: 0.0349 rad per frame, through +-pi.
  Servoing turn(*set, {}, 127.5, 150);
  double yaw = M_PI - 0.3;
  ServoTick t;
  for (int k = 0; k < 20; ++k) {
    t = turn.tick(Px{320, 240}, yaw);
    yaw = std::remainder(yaw + M_PI / 180 * 2, 2 * M_PI);
  }
  EXPECT_NEAR(t.yaw_ff_cnt, -(M_PI / 90 - 0.003) / (M_PI / 255), 0.02);
}

TEST(Servoing, HeadingCommandWrapsAroundPi) {
  auto set = defaults();
  ServoConfig cfg;
  cfg.heading_enabled = true;
  Servoing s(*set, cfg, 127.5, 150);
  const ServoTick t = s.tick(Px{620, 240}, M_PI - 0.01);
  ASSERT_TRUE(t.heading_cmd_rad.has_value());
  EXPECT_LT(*t.heading_cmd_rad, 0);  // wrapped into (-pi, pi]
  EXPECT_NEAR(std::remainder(*t.heading_cmd_rad - (M_PI - 0.01 + t.heading_change_rad), 2 * M_PI),
              0, 1e-12);
}

TEST(Servoing, ASwappedControllerIsUsedFromTheNextTick) {
  auto set = defaults();
  Servoing s(*set, {}, 127.5, 150);
  const ServoTick before = s.tick(Px{400, 240}, 0);
  EXPECT_EQ(before.pan_version, 1u);
  // Version 2 doubles the output range: the same error moves the platform further.
  std::string text = read_text("pan.json");
  text.replace(text.find("\"version\": 1"), 12, "\"version\": 2");
  text.replace(text.find("\"range\": [-40, 40]"), 18, "\"range\": [-80, 80]");
  auto v = set->install("pan", text);
  ASSERT_TRUE(v.ok()) << v.error();
  s.reset();
  const ServoTick after = s.tick(Px{400, 240}, 0);
  EXPECT_EQ(after.pan_version, 2u);
  EXPECT_NEAR(after.pan_move_cnt, 2 * before.pan_move_cnt, 1e-9);
}

}  // namespace
}  // namespace vireo::control

namespace vireo::control {
namespace {

// The exact file of every version a slot holds can be asked for (the tuner starts from what
// flies; the flight log attaches it); a version rolled out of the history has none.
TEST(ControllerSetFiles, EveryHeldVersionGivesBackItsExactFile) {
  auto set = defaults();
  const std::string v1 = read_text("pan.json");
  EXPECT_EQ(set->file("pan", 1), v1);
  EXPECT_EQ(set->file("pan", 2), std::nullopt);
  EXPECT_EQ(set->file("yaw", 1), std::nullopt);
  std::string v2 = v1;
  v2.replace(v2.find("\"version\": 1"), 12, "\"version\": 2");
  ASSERT_TRUE(set->install("pan", v2).ok());
  EXPECT_EQ(set->file("pan", 2), v2);
  EXPECT_EQ(set->file("pan", 1), v1);
  ASSERT_TRUE(set->rollback("pan", 1).ok());
  EXPECT_EQ(set->file("pan", 2), v2);
  // The slot keeps 32 versions: after 40 more installs version 1 is gone, and its file too.
  for (int v = 3; v < 43; ++v) {
    std::string next = v1;
    next.replace(next.find("\"version\": 1"), 12, "\"version\": " + std::to_string(v));
    ASSERT_TRUE(set->install("pan", next).ok());
  }
  EXPECT_EQ(set->file("pan", 1), std::nullopt);
  EXPECT_NE(set->file("pan", 42), std::nullopt);
}

}  // namespace
}  // namespace vireo::control
