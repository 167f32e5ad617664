// Dynamics and flight controller: the documented attitude step response (docs/simulator.md),
// commands held under gusts, translation from tilt, the position loop and waypoints.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/environment.h"
#include "sim/pilot.h"
#include "sim/vehicle.h"

namespace vireo::sim {
namespace {

using geometry::deg;
using geometry::rad;

constexpr double kDt = 0.0025;  // 400 Hz, the simulator's default

struct StepResponse {
  double rise_s = -1;      // 10 % -> 90 %
  double overshoot = 0;    // fraction of the step
  double settling_s = 0;   // last time outside +-2 %
  double final_error = 0;  // fraction, at the end
};

// Response of one axis (0 roll, 1 pitch, 2 yaw rate) to a step command from hover.
StepResponse step_response(int axis, double amplitude, double seconds = 3.0) {
  const VehicleParams vp;
  const FlightControllerParams fc;
  VehicleState s = hover_state(vp, Vec3(0, 0, -20), 0.3);
  FlightCommand c;
  if (axis == 0) c.roll_rad = amplitude;
  if (axis == 1) c.pitch_rad = amplitude;
  if (axis == 2) c.yaw_rate_radps = amplitude;
  StepResponse r;
  double t10 = -1, t90 = -1, peak = 0, f = 0;
  for (int k = 1; k * kDt <= seconds; ++k) {
    s = rk4_step(vp, s, flight_controller(vp, fc, s, c), Vec3::Zero(), kDt);
    const double t = k * kDt;
    const auto e = s.euler();
    const double y = axis == 0 ? e.roll_rad : axis == 1 ? e.pitch_rad : s.body_w_radps.z();
    f = y / amplitude;
    if (t10 < 0 && f >= 0.1) t10 = t;
    if (t90 < 0 && f >= 0.9) t90 = t;
    peak = std::max(peak, f);
    if (std::abs(f - 1) > 0.02) r.settling_s = t;
  }
  r.rise_s = t90 - t10;
  r.overshoot = peak - 1;
  r.final_error = f - 1;
  return r;
}

TEST(FlightController, RollStepMeetsTheDocumentedResponse) {
  for (double amp_deg : {5.0, 10.0, 25.0, -15.0}) {
    const StepResponse r = step_response(0, rad(amp_deg));
    SCOPED_TRACE(amp_deg);
    EXPECT_GT(r.rise_s, 0.20);
    EXPECT_LT(r.rise_s, 0.30);
    EXPECT_LT(r.overshoot, 0.05);
    EXPECT_LT(r.settling_s, 0.80);
    EXPECT_LT(std::abs(r.final_error), 1e-3);
  }
}

TEST(FlightController, PitchStepMeetsTheDocumentedResponse) {
  for (double amp_deg : {5.0, 15.0, -15.0}) {
    const StepResponse r = step_response(1, rad(amp_deg));
    SCOPED_TRACE(amp_deg);
    EXPECT_GT(r.rise_s, 0.20);
    EXPECT_LT(r.rise_s, 0.30);
    EXPECT_LT(r.overshoot, 0.05);
    EXPECT_LT(r.settling_s, 0.80);
    EXPECT_LT(std::abs(r.final_error), 1e-3);
  }
}

TEST(FlightController, YawRateStepMeetsTheDocumentedResponse) {
  for (double rate_dps : {30.0, 60.0, -90.0}) {
    const StepResponse r = step_response(2, rad(rate_dps));
    SCOPED_TRACE(rate_dps);
    EXPECT_GT(r.rise_s, 0.15);
    EXPECT_LT(r.rise_s, 0.30);
    EXPECT_LT(r.overshoot, 0.02);
    EXPECT_LT(r.settling_s, 0.50);
    EXPECT_LT(std::abs(r.final_error), 1e-3);
  }
}

TEST(FlightController, HoldsAttitudeAndAltitudeInGusts) {
  const VehicleParams vp;
  const FlightControllerParams fc;
  VehicleState s = hover_state(vp, Vec3(0, 0, -20), 0);
  WindParams wp;
  wp.mean_ned_mps = Vec3(3, -2, 0);
  wp.gust_sigma_mps = 1.5;
  Wind wind(wp, 7);
  FlightCommand c;
  c.roll_rad = rad(20);
  c.pitch_rad = rad(-8);
  double max_roll_err = 0, max_pitch_err = 0, max_vz = 0;
  for (int k = 0; k < 8 / kDt; ++k) {
    s = rk4_step(vp, s, flight_controller(vp, fc, s, c), wind.value(), kDt);
    wind.step(kDt);
    if (k * kDt < 1.0) continue;
    const auto e = s.euler();
    max_roll_err = std::max(max_roll_err, std::abs(e.roll_rad - c.roll_rad));
    max_pitch_err = std::max(max_pitch_err, std::abs(e.pitch_rad - c.pitch_rad));
    max_vz = std::max(max_vz, std::abs(s.world_v_mps.z()));
  }
  EXPECT_LT(deg(max_roll_err), 0.2);
  EXPECT_LT(deg(max_pitch_err), 0.2);
  EXPECT_LT(max_vz, 0.3);  // the collective's tilt compensation holds altitude
}

TEST(Vehicle, TiltAcceleratesLikeThrustTilted) {
  // Nose down 10 deg from rest, no wind: forward acceleration g tan(10 deg) before drag builds up.
  const VehicleParams vp;
  const FlightControllerParams fc;
  VehicleState s = hover_state(vp, Vec3(0, 0, -20), 0);
  FlightCommand c;
  c.pitch_rad = rad(-10);
  for (int k = 0; k < 0.6 / kDt; ++k)
    s = rk4_step(vp, s, flight_controller(vp, fc, s, c), Vec3::Zero(), kDt);
  const double v0 = s.world_v_mps.x();
  for (int k = 0; k < 0.5 / kDt; ++k)
    s = rk4_step(vp, s, flight_controller(vp, fc, s, c), Vec3::Zero(), kDt);
  const double a = (s.world_v_mps.x() - v0) / 0.5;
  const double speed = s.world_v_mps.x();
  const double drag =
      (vp.linear_drag_nspm.x() * speed + vp.quadratic_drag_ns2pm2 * speed * speed) / vp.mass_kg;
  EXPECT_NEAR(a, kGravity_mps2 * std::tan(rad(10)) - drag, 0.15);
  EXPECT_GT(speed, 0.5);
  EXPECT_NEAR(s.world_v_mps.y(), 0, 1e-6);
  // Roll right: accelerates to the right (east when heading north).
  VehicleState r = hover_state(vp, Vec3(0, 0, -20), 0);
  c = {};
  c.roll_rad = rad(10);
  for (int k = 0; k < 1.0 / kDt; ++k)
    r = rk4_step(vp, r, flight_controller(vp, fc, r, c), Vec3::Zero(), kDt);
  EXPECT_GT(r.world_v_mps.y(), 0.5);
}

TEST(Vehicle, QuaternionStaysUnitAndHemisphereStable) {
  const VehicleParams vp;
  const FlightControllerParams fc;
  VehicleState s = hover_state(vp, Vec3(0, 0, -20), 3.0);
  FlightCommand c;
  c.yaw_rate_radps = rad(90);
  for (int k = 0; k < 20 / kDt; ++k) {
    s = rk4_step(vp, s, flight_controller(vp, fc, s, c), Vec3::Zero(), kDt);
    ASSERT_NEAR(s.world_q_body.norm(), 1.0, 1e-12);
    ASSERT_GE(s.world_q_body.w(), 0.0);
  }
}

TEST(PositionLoop, HoversInGustsWithinHalfAMetre) {
  const VehicleParams vp;
  const FlightControllerParams fc;
  const Vec3 home(5, -3, -15);
  VehicleState s = hover_state(vp, home, 1.0);
  WindParams wp;
  wp.mean_ned_mps = Vec3(4, 2, 0);
  wp.gust_sigma_mps = 1.0;
  Wind wind(wp, 11);
  HoverPilot pilot({home, 1.0, 5.0}, PositionLoopParams{});
  double sum2 = 0, max_err = 0, max_yaw_err = 0;
  int n = 0;
  for (int k = 0; k < 60 / kDt; ++k) {
    s = rk4_step(vp, s, flight_controller(vp, fc, s, pilot.command(s, kDt)), wind.value(), kDt);
    wind.step(kDt);
    if (k * kDt < 15) continue;  // the integrator learns the mean wind
    const double err = (s.world_p_m - home).norm();
    sum2 += err * err;
    ++n;
    max_err = std::max(max_err, err);
    max_yaw_err = std::max(max_yaw_err, std::abs(geometry::wrap_pi(s.euler().yaw_rad - 1.0)));
  }
  const double rms = std::sqrt(sum2 / n);
  RecordProperty("hover_rms_m", std::to_string(rms));
  EXPECT_LT(rms, 0.5);
  EXPECT_LT(max_err, 1.2);
  EXPECT_LT(deg(max_yaw_err), 1.0);
}

TEST(WaypointPilot, ReachesEveryWaypointWithinTolerance) {
  const VehicleParams vp;
  const FlightControllerParams fc;
  VehicleState s = hover_state(vp, Vec3(0, 0, -10), 0);
  WaypointPlan plan;
  plan.acceptance_radius_m = 1.0;
  plan.waypoints = {{Vec3(20, 0, -10), std::nullopt, 4.0, 1.0},
                    {Vec3(20, 20, -15), std::nullopt, 4.0, 1.0},
                    {Vec3(0, 20, -15), geometry::rad(90), 3.0, 1.0},
                    {Vec3(0, 0, -10), std::nullopt, 3.0, 0.0}};
  WaypointPilot pilot(plan, PositionLoopParams{}, 0);
  WindParams wp;
  wp.mean_ned_mps = Vec3(2, 1, 0);
  wp.gust_sigma_mps = 0.7;
  Wind wind(wp, 3);
  std::vector<double> closest(plan.waypoints.size(), 1e9);
  double t_all = -1;
  for (int k = 0; k < 120 / kDt; ++k) {
    const double t = k * kDt;
    s = rk4_step(vp, s, flight_controller(vp, fc, s, pilot.command(s, t, kDt)), wind.value(), kDt);
    wind.step(kDt);
    for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
      closest[i] = std::min(closest[i], (s.world_p_m - plan.waypoints[i].world_p_m).norm());
    }
    if (t_all < 0 && pilot.reached_count() == plan.waypoints.size()) t_all = t;
  }
  for (std::size_t i = 0; i < closest.size(); ++i) EXPECT_LT(closest[i], 1.0) << "waypoint " << i;
  EXPECT_EQ(pilot.reached_count(), plan.waypoints.size());
  EXPECT_GT(t_all, 0);
  EXPECT_LT(t_all, 80);
  // Holds the last one (not looping).
  EXPECT_LT((s.world_p_m - plan.waypoints.back().world_p_m).norm(), 0.6);
}

TEST(ManualPilot, FliesTheStrongMovementsOfAHandFlownFlight) {
  const VehicleParams vp;
  const FlightControllerParams fc;
  const Vec3 home(0, 0, -20);
  VehicleState s = hover_state(vp, home, 0);
  ManualPilotParams mp;
  mp.home_world_p_m = home;
  ManualPilot pilot(mp, PositionLoopParams{}, 42);
  double max_roll = 0, min_roll = 0, max_pitch = 0, min_pitch = 0, max_dist = 0, max_alt_err = 0;
  double yaw_unwrapped = 0, prev_yaw = 0, max_turn = 0, turn_start = 0;
  for (int k = 0; k < 30 / kDt; ++k) {
    const double t = k * kDt;
    s = rk4_step(vp, s, flight_controller(vp, fc, s, pilot.command(s, t, kDt)), Vec3::Zero(), kDt);
    const auto e = s.euler();
    max_roll = std::max(max_roll, deg(e.roll_rad));
    min_roll = std::min(min_roll, deg(e.roll_rad));
    max_pitch = std::max(max_pitch, deg(e.pitch_rad));
    min_pitch = std::min(min_pitch, deg(e.pitch_rad));
    yaw_unwrapped += geometry::wrap_pi(e.yaw_rad - prev_yaw);
    prev_yaw = e.yaw_rad;
    if (std::abs(s.body_w_radps.z()) < rad(5)) turn_start = yaw_unwrapped;
    max_turn = std::max(max_turn, std::abs(yaw_unwrapped - turn_start));
    max_dist =
        std::max(max_dist, std::hypot(s.world_p_m.x() - home.x(), s.world_p_m.y() - home.y()));
    max_alt_err = std::max(max_alt_err, std::abs(s.world_p_m.z() - home.z()));
  }
  RecordProperty("roll_range_deg", std::to_string(min_roll) + ".." + std::to_string(max_roll));
  RecordProperty("pitch_range_deg", std::to_string(min_pitch) + ".." + std::to_string(max_pitch));
  EXPECT_GT(max_roll, 23);
  EXPECT_LT(max_roll, 27);
  EXPECT_LT(min_roll, -23);
  EXPECT_GT(min_roll, -27);
  EXPECT_GT(max_pitch, 13.5);
  EXPECT_LT(max_pitch, 16.5);
  EXPECT_LT(min_pitch, -13.5);
  EXPECT_GT(min_pitch, -16.5);
  EXPECT_GT(deg(max_turn), 350);  // a full yaw turn in one go
  EXPECT_LT(max_dist, 15);        // the pilot brings it back
  EXPECT_LT(max_alt_err, 2.0);
}

TEST(ManualPilot, PlanIsDeterministicForASeed) {
  ManualPilot a({}, {}, 5), b({}, {}, 5), c({}, {}, 6);
  const auto& pa = a.segments_until(300);
  const auto& pb = b.segments_until(300);
  const auto& pc = c.segments_until(300);
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) {
    EXPECT_EQ(pa[i].start_s, pb[i].start_s);
    EXPECT_EQ(pa[i].amplitude, pb[i].amplitude);
  }
  bool differs = pa.size() != pc.size();
  for (std::size_t i = 0; !differs && i < pa.size(); ++i)
    differs = pa[i].amplitude != pc[i].amplitude;
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace vireo::sim
