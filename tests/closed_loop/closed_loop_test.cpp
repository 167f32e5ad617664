// The tracking loop closed in the simulator, against truth (issue 7): the static mark during the
// hand-flown `manual` flight, the van of `track-van`, deselect and reselect as in the paper, and
// a target occluded for 2 s then re-acquired, and a loop running late. 20 s (or shorter) runs here;
// the full-length runs that the bars name come from vireo-closed-loop
// (docs/tracking-and-control.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "closed_loop/harness.h"
#include "io/sources.h"
#include "sim/source.h"

namespace vireo::closed_loop {
namespace {

sim::Scenario scenario(const std::string& name) {
  auto s = sim::load_scenario(name, VIREO_SCENARIO_DIR);
  EXPECT_TRUE(s.ok()) << s.error();
  return s.ok() ? *s : sim::default_scenario();
}

RunConfig config(double duration_s) {
  RunConfig c;
  c.duration_s = duration_s;
  c.controllers_dir = VIREO_CONTROLLERS_DIR;
  return c;
}

bool tracking(const FrameRecord& f) {
  return f.state == tracking::TrackState::tracking;
}

// The first 20 s of `manual` hold a full roll doublet (±25°), a pitch doublet (±15°) and the
// start of a 60°/s yaw turn, which the heading controller replaces (the switch is on for the
// manual pilot, as the tool's default). The 60-s bars apply unscaled: the full run measures
// RMS 11.4 px, max 44.7 px.
TEST(ClosedLoop, StaticMarkStaysCentredDuringManualFlight) {
  const sim::Scenario s = scenario("manual");
  RunConfig c = config(20);
  c.heading_enabled = heading_by_default(s);
  ASSERT_TRUE(c.heading_enabled);
  const RunResult r = run(s, c);
  ASSERT_TRUE(r.error.empty()) << r.error;
  const Metrics& m = r.metrics;
  ASSERT_TRUE(m.lock_s.has_value());
  EXPECT_LE(*m.lock_s, 0.25);
  EXPECT_LE(m.rms_px, 15) << table(r);
  EXPECT_LE(m.max_px, 60) << table(r);
  EXPECT_EQ(m.longest_untracked_s, 0) << table(r);
  // The tracker stays on the mark (not on the grass around it).
  EXPECT_LE(m.drift_u.max_abs, 3) << table(r);
  EXPECT_LE(m.drift_v.max_abs, 3) << table(r);
  // Without the loop the same flight moves the mark hundreds of pixels: the bar is not free.
  RunConfig open = c;
  open.duration_s = 4;
  open.select_at_s = 100;  // never selected: the platform stays where it is
  const RunResult o = run(s, open);
  double worst = 0;
  for (const FrameRecord& f : o.frames) {
    if (f.truth_valid) worst = std::max(worst, std::hypot(f.err_u_px, f.err_v_px));
  }
  EXPECT_GT(worst, 120);
}

// Issue 19: the same 20 s under real camera conditions (manual-real: auto-exposure with ±25 %
// swings, up to 7 px of motion blur on the tracking image during the doublets, vignetting, noise,
// JPEG 85). Measured: RMS 12.3 px (clean 12.1), max 44.8, tracker within 3.9 px of truth; over
// 60 s RMS 15.1 px, max 44.9, tracker - truth RMS 2.6 / 2.8 px, max 9.4.
TEST(ClosedLoop, StaticMarkStaysCentredUnderRealCameraConditions) {
  const sim::Scenario s = scenario("manual-real");
  RunConfig c = config(20);
  c.heading_enabled = heading_by_default(s);
  const RunResult r = run(s, c);
  ASSERT_TRUE(r.error.empty()) << r.error;
  const Metrics& m = r.metrics;
  EXPECT_EQ(m.longest_untracked_s, 0) << table(r);
  EXPECT_LE(m.rms_px, 15) << table(r);
  EXPECT_LE(m.max_px, 60) << table(r);
  EXPECT_LE(m.drift_u.max_abs, 6) << table(r);
  EXPECT_LE(m.drift_v.max_abs, 6) << table(r);
}

// Issue 12: hovering over the static mark the servos rest instead of chattering. Before, the
// tilt controller's output changed sign on 80 % of the frames (pan 63 %) and the tilt command
// travelled 38 counts/s for an error of 1.6 px RMS: the centroid of wide output terms clipped at
// tiny degrees gave ~1 count for 1 px, and the raw heading difference fed its noise into the
// pan. Measured over 20 s (60 s: 2.7 % / 5.5 %, RMS 1.7 px).
TEST(ClosedLoop, HoverOverTheStaticMarkDoesNotChatter) {
  const RunResult r = run(scenario("hover-static-target"), config(20));
  ASSERT_TRUE(r.error.empty()) << r.error;
  const Metrics& m = r.metrics;
  EXPECT_LE(m.pan.move_sign_changes, 0.10) << table(r);
  EXPECT_LE(m.tilt.move_sign_changes, 0.10) << table(r);
  // The commands too (the pan's includes the yaw feed-forward).
  EXPECT_LE(m.pan.cmd_sign_changes, 0.10) << table(r);
  EXPECT_LE(m.tilt.cmd_sign_changes, 0.10) << table(r);
  EXPECT_LE(m.pan.travel_cnt_per_s, 3) << table(r);
  EXPECT_LE(m.tilt.travel_cnt_per_s, 3) << table(r);
  EXPECT_LE(m.rms_px, 2) << table(r);
  EXPECT_EQ(m.longest_untracked_s, 0) << table(r);
}

// Hover over the van's 60 x 40 m loop, heading switch off: the pan follows the van, and the
// heading takes over when the pan goes far off centre. 20 s include the first corner.
TEST(ClosedLoop, VanIsNeverLostInTrackVan) {
  const sim::Scenario s = scenario("track-van");
  RunConfig c = config(20);
  c.heading_enabled = heading_by_default(s);
  ASSERT_FALSE(c.heading_enabled);
  const RunResult r = run(s, c);
  ASSERT_TRUE(r.error.empty()) << r.error;
  const Metrics& m = r.metrics;
  EXPECT_LE(m.longest_untracked_s, 1.0) << table(r);
  EXPECT_GE(m.tracked_fraction, 0.98) << table(r);
  EXPECT_LE(m.rms_px, 25) << table(r);
  EXPECT_LE(m.max_px, 60) << table(r);
  // The tracker holds a point on the van's visible side, not its 3-D centre: a steady offset.
  EXPECT_LE(std::hypot(m.drift_u.rms, m.drift_v.rms), 20) << table(r);
}

// A loop running three frames late (a loaded computer: the commands of frame k reach the
// platform at frame k + 3). Acting on frames that do not yet show the last commands, the
// paper's loop overshoots and loses the mark within a second; with the platform's reported
// commands the servoing takes the unseen shift off the error and keeps it centred.
TEST(ClosedLoop, ALoopThreeFramesLateKeepsTheMarkWithLatencyCompensation) {
  RunConfig c = config(10);
  c.latency_frames = 3;
  const RunResult r = run(scenario("hover-static-target"), c);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_LE(r.metrics.rms_px, 5) << table(r);  // 20 s measured: RMS 1.8 px, max 6.6 px
  EXPECT_LE(r.metrics.max_px, 15) << table(r);
  EXPECT_EQ(r.metrics.longest_untracked_s, 0) << table(r);
  // Without the compensation the same run loses the mark: the test is not free.
  c.compensate_latency = false;
  const RunResult u = run(scenario("hover-static-target"), c);
  ASSERT_TRUE(u.error.empty()) << u.error;
  EXPECT_GT(u.metrics.rms_px, 50) << table(u);
  EXPECT_LT(u.metrics.tracked_fraction, 0.5) << table(u);
}

// The paper's deselect / reselect: release, the platform holds without a jump, select again
// from the true projection, re-lock and centre the target again.
TEST(ClosedLoop, DeselectHoldsAndReselectRelocks) {
  RunConfig c = config(12);
  c.release_at_s = 5;
  c.reselect_at_s = 8;
  const RunResult r = run(scenario("hover-static-target"), c);
  ASSERT_TRUE(r.error.empty()) << r.error;
  const FrameRecord* before = nullptr;
  double released_s = -1, relocked_s = -1, max_step_cnt = 0;
  const FrameRecord* prev = nullptr;
  for (const FrameRecord& f : r.frames) {
    if (f.selected && released_s < 0) before = &f;  // the loop's last command before release
    if (!f.selected && f.t_s >= 5 && f.t_s < 8) {
      if (released_s < 0) released_s = f.t_s;
      ASSERT_NE(before, nullptr);
      EXPECT_EQ(f.state, tracking::TrackState::idle);
      EXPECT_NEAR(f.tick.pan_cmd, before->tick.pan_cmd, 1e-9) << f.t_s;  // hold, no jump
      EXPECT_NEAR(f.tick.tilt_cmd, before->tick.tilt_cmd, 1e-9) << f.t_s;
    }
    if (f.t_s >= 8 && relocked_s < 0 && f.selected && tracking(f)) relocked_s = f.t_s;
    if (prev && f.selected && prev->t_s >= 4) {
      max_step_cnt = std::max({max_step_cnt, std::abs(f.tick.pan_cmd - prev->tick.pan_cmd),
                               std::abs(f.tick.tilt_cmd - prev->tick.tilt_cmd)});
    }
    prev = &f;
  }
  EXPECT_NEAR(released_s, 5, 0.05);
  EXPECT_GE(relocked_s, 8);
  EXPECT_LE(relocked_s, 8.1);
  // The PD controllers jitter by a few counts per frame (docs/tracking-and-control.md); a jump
  // from a stale command on re-selection would be tens of counts.
  EXPECT_LE(max_step_cnt, 6) << "servo command jumps around the release and re-selection";
  const Metrics after = measure(r.frames, 8.5);
  EXPECT_LE(after.rms_px, 6) << table(r);
  EXPECT_LE(after.max_px, 20) << table(r);
  EXPECT_EQ(after.longest_untracked_s, 0);
}

// An occluder over the mark for 2 s: the tracker reports the loss, the controllers hold, and the
// mark is re-acquired when it shows again.
TEST(ClosedLoop, OccludedTargetIsLostHeldAndReacquired) {
  RunConfig c = config(10);
  c.occlude_s = {{4.0, 6.0}};
  const RunResult r = run(scenario("hover-static-target"), c);
  ASSERT_TRUE(r.error.empty()) << r.error;
  double lost_s = -1, back_s = -1;
  const FrameRecord* last_tracked = nullptr;
  for (const FrameRecord& f : r.frames) {
    if (f.t_s < 4 && tracking(f)) last_tracked = &f;
    if (f.t_s >= 4 && lost_s < 0 && f.state == tracking::TrackState::lost) lost_s = f.t_s;
    if (f.t_s >= 4 && !tracking(f) && f.t_s < 6) {
      ASSERT_NE(last_tracked, nullptr);
      EXPECT_FALSE(f.tick.target);
      EXPECT_DOUBLE_EQ(f.tick.pan_move_cnt, 0);
      EXPECT_NEAR(f.tick.pan_cmd, last_tracked->tick.pan_cmd, 1e-9) << f.t_s;
      EXPECT_NEAR(f.tick.tilt_cmd, last_tracked->tick.tilt_cmd, 1e-9) << f.t_s;
    }
    if (f.t_s >= 6 && back_s < 0 && tracking(f)) back_s = f.t_s;
  }
  EXPECT_GE(lost_s, 4);
  EXPECT_LE(lost_s, 4.5);
  EXPECT_GE(back_s, 6);
  EXPECT_LE(back_s, 7) << table(r);
  const Metrics after = measure(r.frames, back_s + 0.5);
  EXPECT_LE(after.rms_px, 8) << table(r);
  EXPECT_LE(std::hypot(after.drift_u.max_abs, after.drift_v.max_abs), 4) << table(r);
}

}  // namespace
}  // namespace vireo::closed_loop
