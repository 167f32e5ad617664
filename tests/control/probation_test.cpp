#include "control/probation.h"

#include <gtest/gtest.h>

namespace vireo::control {
namespace {

constexpr std::int64_t kMs = 1'000'000;

// Ticks at 30 Hz from `from_ms` for `for_ms`, each with the same state and error.
void ticks(Probation& p, std::int64_t from_ms, std::int64_t for_ms, TargetState s, double e) {
  for (std::int64_t t = from_ms; t < from_ms + for_ms; t += 33) p.observe_tick(t * kMs, s, e);
}

TEST(Probation, WindowPassedWithinLimitsKeepsTheVersion) {
  Probation p({.window_s = 5, .max_error_rms_px = 50}, 0);
  ticks(p, 0, 4990, TargetState::tracking, 30);
  EXPECT_FALSE(p.verdict(4990 * kMs).has_value());
  EXPECT_NEAR(p.time_left_s(4000 * kMs), 1.0, 1e-9);
  const auto& v = p.verdict(5000 * kMs);
  ASSERT_TRUE(v.has_value());
  EXPECT_TRUE(v->keep);
  EXPECT_NEAR(v->error_rms_px, 30, 1e-9);
  EXPECT_EQ(v->samples, 152u);
  EXPECT_EQ(v->reason, "kept after 5.0 s, error RMS 30.0 px");
  EXPECT_EQ(p.time_left_s(5000 * kMs), 0);
}

TEST(Probation, ErrorRmsAboveTheBoundRollsBackOnceThereIsASecondOfEvidence) {
  Probation p({.window_s = 10, .max_error_rms_px = 100, .max_error_px = 0}, 0);
  // A sign-flipped controller drives the error up 200 px/s from 20 px.
  std::optional<std::int64_t> decided_ms;
  for (std::int64_t t = 0; t < 10000 && !decided_ms; t += 33) {
    p.observe_tick(t * kMs, TargetState::tracking, 20 + 0.2 * static_cast<double>(t));
    if (p.verdict(t * kMs)) decided_ms = t;
  }
  ASSERT_TRUE(decided_ms.has_value());
  const auto& v = *p.verdict(*decided_ms * kMs);
  EXPECT_FALSE(v.keep);
  EXPECT_GT(v.error_rms_px, 100);
  // RMS of 20 + 0.2 t over [0, T] first exceeds 100 px near T = 0.8 s; judged from 1 s.
  EXPECT_GE(*decided_ms, 1000);
  EXPECT_LE(*decided_ms, 1100);
  EXPECT_EQ(v.reason.rfind("error RMS ", 0), 0u) << v.reason;
  EXPECT_NE(v.reason.find("above the limit 100.0 px after 1.0 s"), std::string::npos) << v.reason;
}

TEST(Probation, OneOutlierFrameIsJudgedWithASecondOfEvidence) {
  // A 600 px frame alone would be far above a 120 px bound; judged only after 1 s of tracking,
  // it is one of 31 samples: sqrt((600² + 30·5²) / 31) = 107.9 px, below.
  Probation p({.window_s = 3, .max_error_rms_px = 120}, 0);
  p.observe_tick(0, TargetState::tracking, 600);
  ticks(p, 33, 2967, TargetState::tracking, 5);
  ASSERT_TRUE(p.verdict(3000 * kMs).has_value());
  EXPECT_TRUE(p.verdict(3000 * kMs)->keep) << p.verdict(3000 * kMs)->reason;
  // The same frame with a 100 px bound: rolled back at the first judged tick.
  Probation q({.window_s = 3, .max_error_rms_px = 100}, 0);
  q.observe_tick(0, TargetState::tracking, 600);
  ticks(q, 33, 2967, TargetState::tracking, 5);
  ASSERT_TRUE(q.verdict(3000 * kMs).has_value());
  EXPECT_FALSE(q.verdict(3000 * kMs)->keep);
  EXPECT_NE(q.verdict(3000 * kMs)->reason.find("after 1.0 s"), std::string::npos);
}

TEST(Probation, ARunawayIsCaughtByThePeakLimitOnTwoTicksInARow) {
  // The error of a pan controller with its sign flipped, as the real agent logged it (px, 30 Hz):
  // a second near zero, then 3 px to the image edge in half a second.
  const double runaway[] = {1.8, 3.2, 4.8, 7.0, 12.5, 26.6, 50.8, 83.6, 117.5, 152.3, 188.4, 224.0};
  Probation p({.window_s = 10}, 0);
  ticks(p, 0, 1000, TargetState::tracking, 1.5);
  std::int64_t t_ms = 1000;
  std::optional<double> decided_at;
  for (double e : runaway) {
    p.observe_tick(t_ms * kMs, TargetState::tracking, e);
    if (p.verdict(t_ms * kMs) && !decided_at) decided_at = e;
    t_ms += 33;
  }
  ASSERT_TRUE(decided_at.has_value());
  EXPECT_EQ(*decided_at, 117.5);  // 83.6 is the first tick above 80 px, 117.5 the second
  EXPECT_FALSE(p.verdict(t_ms * kMs)->keep);
  // The RMS so far (~42 px) was far from its 120 px bound: only the peak limit saw it in time.
  EXPECT_LT(p.verdict(t_ms * kMs)->error_rms_px, 60);
  EXPECT_EQ(p.verdict(t_ms * kMs)->reason.rfind("error 117.5 px above the peak limit 80.0 px", 0),
            0u)
      << p.verdict(t_ms * kMs)->reason;

  // One frame above (a tracker jump) is not a runaway.
  Probation q({.window_s = 2}, 0);
  ticks(q, 0, 500, TargetState::tracking, 2);
  q.observe_tick(500 * kMs, TargetState::tracking, 180);
  ticks(q, 533, 1467, TargetState::tracking, 2);
  ASSERT_TRUE(q.verdict(2000 * kMs).has_value());
  EXPECT_TRUE(q.verdict(2000 * kMs)->keep) << q.verdict(2000 * kMs)->reason;
}

TEST(Probation, TargetLostAfterTrackingRollsBack) {
  Probation p({.window_s = 10, .max_error_rms_px = 0, .max_error_px = 0}, 0);
  ticks(p, 0, 2000, TargetState::tracking, 300);  // no error limits: large errors pass
  ticks(p, 2000, 500, TargetState::coasting, 0);
  EXPECT_FALSE(p.verdict(2500 * kMs).has_value());
  p.observe_tick(2500 * kMs, TargetState::lost, 0);
  const auto& v = p.verdict(2500 * kMs);
  ASSERT_TRUE(v.has_value());
  EXPECT_FALSE(v->keep);
  EXPECT_EQ(v->reason, "target lost 2.5 s into the probation");
}

TEST(Probation, ATargetAlreadyLostOrNeverSelectedIsNotTheVersionsFault) {
  Probation p({.window_s = 2}, 0);
  ticks(p, 0, 1000, TargetState::lost, 0);
  ticks(p, 1000, 1000, TargetState::idle, 0);
  const auto& v = p.verdict(2000 * kMs);
  ASSERT_TRUE(v.has_value());
  EXPECT_TRUE(v->keep);
  EXPECT_EQ(v->reason, "kept after 2.0 s (no target was tracked)");
}

TEST(Probation, TargetLostWithTheLimitOffIsKept) {
  Probation p({.window_s = 2, .on_target_lost = false}, 0);
  ticks(p, 0, 1000, TargetState::tracking, 10);
  ticks(p, 1000, 1000, TargetState::lost, 0);
  ASSERT_TRUE(p.verdict(2000 * kMs).has_value());
  EXPECT_TRUE(p.verdict(2000 * kMs)->keep);
}

TEST(Probation, LinkLostInTheWindowRollsBackAfterItDoesNot) {
  Probation p({.window_s = 5}, 0);
  p.observe_link(1000 * kMs, true);
  p.observe_link(3200 * kMs, false);
  ASSERT_TRUE(p.verdict(3200 * kMs).has_value());
  EXPECT_FALSE(p.verdict(3200 * kMs)->keep);
  EXPECT_EQ(p.verdict(3200 * kMs)->reason,
            "link to the ground station lost 3.2 s into the probation");

  Probation q({.window_s = 5}, 0);
  q.observe_link(5000 * kMs, false);  // the window has passed
  ASSERT_TRUE(q.verdict(5000 * kMs).has_value());
  EXPECT_TRUE(q.verdict(5000 * kMs)->keep);

  Probation r({.window_s = 5, .on_link_lost = false}, 0);
  r.observe_link(1000 * kMs, false);
  EXPECT_FALSE(r.verdict(1000 * kMs).has_value());
}

TEST(Probation, AVerdictNeverChanges) {
  Probation p({.window_s = 5}, 0);
  p.observe_link(100 * kMs, false);
  ASSERT_FALSE(p.verdict(100 * kMs)->keep);
  ticks(p, 200, 6000, TargetState::tracking, 1);
  EXPECT_FALSE(p.verdict(7000 * kMs)->keep);
  EXPECT_EQ(p.samples(), 0u);
}

TEST(Probation, NoWindowKeepsAtOnce) {
  Probation p({.window_s = 0}, 42);
  ASSERT_TRUE(p.verdict(42).has_value());
  EXPECT_TRUE(p.verdict(42)->keep);
}

}  // namespace
}  // namespace vireo::control
