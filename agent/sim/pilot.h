/// @file
/// What flies the vehicle: the outer position loop (waypoints, hold/hover) and a model of a human
/// pilot flying by hand. Each produces a FlightCommand for the flight controller from the vehicle's
/// true state (a pilot sees the helicopter; the autopilot's own errors are small next to the
/// tracking errors this simulator is for).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "sim/random.h"
#include "sim/vehicle.h"

namespace vireo::sim {

/// Outer loop: position -> velocity (P, saturated) -> acceleration (PI) -> tilt commands in the
/// heading frame; altitude -> climb rate (P); heading -> yaw rate (P).
struct PositionLoopParams {
  double position_gain_per_s = 0.9;
  double velocity_gain_per_s = 1.6;
  double velocity_integral_gain_per_s2 = 0.35;
  double max_integral_mps2 = 2.5;
  double max_speed_mps = 5.0;
  double max_tilt_rad = 0.35;  ///< 20 deg
  double altitude_gain_per_s = 1.0;
  double max_climb_rate_mps = 2.0;
  double heading_gain_per_s = 1.5;
  double max_yaw_rate_radps = 0.8;
};

struct PositionTarget {
  Vec3 world_p_m = Vec3::Zero();
  double yaw_rad = 0;
  double max_speed_mps = 5.0;  ///< below the loop's own limit when a waypoint asks for it
};

class PositionLoop {
 public:
  explicit PositionLoop(PositionLoopParams p = {}) : p_(p) {}
  FlightCommand command(const VehicleState& s, const PositionTarget& target, double dt_s);
  void reset() { integral_.setZero(); }
  const PositionLoopParams& params() const { return p_; }

 private:
  PositionLoopParams p_;
  Vec3 integral_ = Vec3::Zero();
};

/// Yaw rate that turns `yaw_rad` toward `target_yaw_rad` the short way: k * wrap(err), clamped.
double heading_rate(double target_yaw_rad, double yaw_rad, double gain_per_s, double max_radps);

struct Waypoint {
  Vec3 world_p_m = Vec3::Zero();
  std::optional<double> yaw_rad;  ///< none: face the direction of travel
  double speed_mps = 3.0;
  double hold_s = 0.0;  ///< time to stay once reached
};

struct WaypointPlan {
  std::vector<Waypoint> waypoints;
  bool loop = false;  ///< after the last, start again; otherwise hold at the last
  double acceptance_radius_m = 1.0;
};

class WaypointPilot {
 public:
  WaypointPilot(WaypointPlan plan, PositionLoopParams loop, double start_yaw_rad);
  FlightCommand command(const VehicleState& s, double t_s, double dt_s);
  std::size_t current_index() const { return index_; }
  /// Waypoints reached so far (counting repeats when looping).
  std::size_t reached_count() const { return reached_; }

 private:
  WaypointPlan plan_;
  PositionLoop loop_;
  std::size_t index_ = 0;
  std::size_t reached_ = 0;
  std::optional<double> reached_at_s_;
  double yaw_target_;
};

/// Hold (hover) at a point and heading.
class HoverPilot {
 public:
  HoverPilot(PositionTarget target, PositionLoopParams loop) : target_(target), loop_(loop) {}
  FlightCommand command(const VehicleState& s, double dt_s) {
    return loop_.command(s, target_, dt_s);
  }
  const PositionTarget& target() const { return target_; }

 private:
  PositionTarget target_;
  PositionLoop loop_;
};

/// A safety pilot flying by hand with strong movements, as in the paper's manual flight: roll and
/// pitch doublets to full amplitude, full yaw turns, circling stick, with short recoveries toward
/// the home point in between. The maneuver sequence is drawn from the seed; the first cycle always
/// contains a full-amplitude roll doublet, pitch doublet and a 360 deg turn. The pilot's hand is a
/// critically damped second-order filter on the stick targets; altitude is held throughout.
struct ManualPilotParams {
  double roll_amplitude_rad = geometry::rad(25);
  double pitch_amplitude_rad = geometry::rad(15);
  double yaw_turn_rate_radps = geometry::rad(60);
  double hand_time_constant_s = 0.18;
  double recovery_s = 2.0;  ///< nominal length of a recovery between maneuvers
  Vec3 home_world_p_m = Vec3::Zero();
  double home_yaw_rad = 0;
};

class ManualPilot {
 public:
  enum class Maneuver { recover, roll_doublet, pitch_doublet, yaw_turn, circle };
  struct Segment {
    Maneuver maneuver;
    double start_s, duration_s;
    double amplitude;  ///< rad (roll/pitch/circle) or rad/s (yaw turn), signed
  };

  ManualPilot(ManualPilotParams p, PositionLoopParams recovery_loop, std::uint64_t seed);
  FlightCommand command(const VehicleState& s, double t_s, double dt_s);
  /// The plan up to at least t_s (extended as the flight goes on).
  const std::vector<Segment>& segments_until(double t_s);

 private:
  void extend_to(double t_s);
  void append(Maneuver m, double duration_s, double amplitude);

  ManualPilotParams p_;
  PositionLoop recovery_;
  Rng rng_;
  std::vector<Segment> plan_;
  double plan_end_s_ = 0;
  std::size_t cursor_ = 0;
  // Hand filter state (roll, pitch, yaw rate) and its rate.
  Vec3 hand_ = Vec3::Zero();
  Vec3 hand_rate_ = Vec3::Zero();
};

}  // namespace vireo::sim
