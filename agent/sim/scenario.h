/// @file
/// A scenario: everything a simulated flight needs — the world, the wind, the vehicle and its
/// start, who flies it (a manual pilot, waypoints, or hover), the targets, the sensors and the
/// camera rig. Scenarios are YAML files in resources/scenarios/ (format: docs/simulator.md);
/// this parser takes the text, so the library does no file I/O (agent/io loads files by name).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/result.h"
#include "render/world.h"
#include "sim/environment.h"
#include "sim/pilot.h"
#include "sim/rig.h"
#include "sim/sensors.h"
#include "sim/targets.h"
#include "sim/vehicle.h"

namespace vireo::sim {

enum class PilotMode { manual, waypoints, hover };

struct Scenario {
  std::string name = "default";
  std::string description;
  std::uint64_t seed = 1;  ///< default seed (the command line's --seed overrides it)
  double duration_s = 60;  ///< default length (--duration overrides it)

  render::WorldConfig world;  ///< world.seed is derived from `seed` by the Simulator
  WindParams wind;
  VibrationParams vibration;
  VehicleParams vehicle;
  FlightControllerParams flight_controller;
  PositionLoopParams position_loop;
  geometry::Vec3 start_world_p_m{0, 0, -20};
  double start_yaw_rad = 0;

  PilotMode pilot = PilotMode::hover;
  ManualPilotParams manual;  ///< home = the start unless set
  WaypointPlan waypoints;
  PositionTarget hover;  ///< default: the start position and heading

  double physics_rate_hz = 400;
  double truth_rate_hz = 200;
  double pantilt_rate_hz = 50;
  OnboardParams onboard;
  GpsParams gps;
  ImuBiasParams imu;
  PanTiltParams pantilt;
  RigParams rig;
  std::vector<CameraSpec> cameras;  ///< default_rig(rig, pantilt) with the file's changes
  std::vector<TargetSpec> targets;
};

/// A scenario with every default: hover at 20 m, default rig, no targets.
Scenario default_scenario();

/// Parses scenario YAML. `source` names the text in error messages (usually the file name):
/// "manual.yaml:12: field 'pilot.mode': expected one of manual, waypoints, hover, got 'fly'".
base::Result<Scenario, std::string> parse_scenario(const std::string& yaml_text,
                                                   const std::string& source);

std::string to_string(PilotMode m);

}  // namespace vireo::sim
