/// @file
/// The simulator: a vehicle flying a scenario, its sensors and its cameras, stepped in lock-step
/// at a fixed physics rate (RK4, 400 Hz by default) and handed out as one stream of events in
/// timestamp order — camera frames (rendered by vireo::render), truth, onboard IMU/EKF state,
/// GPS and pan-tilt samples. Deterministic: the same scenario and seed give the same events,
/// bit for bit. Pure: no files, clocks or threads (pacing to real time is the caller's).
///
/// Commands from outside (the tracking controllers): pan-tilt servo commands and a heading
/// command. A command given after `next()` returned an event stamped t takes effect from the
/// first physics step after t.
///
/// Thread-safety: none; one thread drives a Simulator.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "render/omni_renderer.h"
#include "render/pinhole_renderer.h"
#include "render/world.h"
#include "sensor/samples.h"
#include "sim/camera_effects.h"
#include "sim/environment.h"
#include "sim/pilot.h"
#include "sim/scenario.h"
#include "sim/sensors.h"
#include "sim/targets.h"
#include "sim/vehicle.h"

namespace vireo::sim {

struct CameraFrame {
  std::string camera;    ///< "cam_omni", "cam_left", ...
  int camera_index = 0;  ///< into Simulator::cameras()
  std::int64_t stamp_ns = 0;
  std::uint64_t sequence = 0;  ///< frame number of this camera (dropped frames leave gaps)
  cv::Mat image;               ///< CV_8UC3 BGR
  geometry::Pose world_T_camera = geometry::Pose::Identity();  ///< true pose used to render it
};

using Event = std::variant<sensor::TruthSample, sensor::OnboardSample, sensor::GpsSample,
                           sensor::PanTiltSample, CameraFrame>;

std::int64_t event_stamp_ns(const Event& e);

struct SimulatorOptions {
  std::uint64_t seed = 1;
  double duration_s = 0;  ///< 0 = no end
  /// false: no world, no renderers; frames carry an empty image and masks are empty
  /// (dynamics-only runs and tests).
  bool render = true;
};

class Simulator {
 public:
  /// Builds the world and the renderers (a fraction of a second). `scenario.cameras` that are
  /// disabled produce no frames.
  Simulator(const Scenario& scenario, const SimulatorOptions& options);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// The next event in timestamp order (ties: truth, onboard, gps, pan-tilt, then cameras in rig
  /// order), or nullopt after the duration.
  std::optional<Event> next();

  /// Pan-tilt servo commands, 0..255 each (clamped; non-finite values ignored).
  void command_pantilt(double pan_cmd, double tilt_cmd);
  /// Hold this heading (yaw, rad): replaces the pilot's yaw until release_heading().
  void command_heading(double yaw_rad);
  void release_heading();

  const Scenario& scenario() const { return scenario_; }
  const std::vector<CameraSpec>& cameras() const { return scenario_.cameras; }
  /// The omni renderer's usable-pixel mask (CV_8UC1) of camera `index`; empty for pinholes and
  /// without rendering.
  cv::Mat mask(int camera_index) const;
  /// Precondition: rendering on.
  const render::World& world() const { return *world_; }

  /// Simulated time of the physics state, ns.
  std::int64_t now_ns() const { return t_ns_; }
  /// The true rigid-body state (no vibration) at now_ns().
  const VehicleState& vehicle_state() const { return state_; }
  /// The true state at any instant between the previous and the current physics step
  /// (vibration included), as the truth stream reports it.
  sensor::StateSample truth_at(std::int64_t stamp_ns) const;
  /// The true camera pose at a stamp in the same window.
  geometry::Pose world_T_camera(int camera_index, std::int64_t stamp_ns) const;
  const PanTilt& pantilt() const { return pantilt_; }
  std::vector<TargetState> targets_at(std::int64_t stamp_ns) const;

 private:
  struct Stream {
    enum class Kind { truth, onboard, gps, pantilt, camera } kind;
    int camera_index = -1;
    double rate_hz = 1;
    std::uint64_t n = 0;  ///< index of the next sample
    std::int64_t next_ns = 0;
  };
  struct Snapshot {
    std::int64_t t_ns;
    VehicleState state;
    double pan_rad, tilt_rad;
  };

  void step_physics();
  FlightCommand pilot_command(double t_s, double dt_s);
  Snapshot interpolate(std::int64_t stamp_ns) const;
  sensor::StateSample rigid_sample(const Snapshot& s) const;
  Event make(Stream& st);
  static std::int64_t stamp_of(double rate_hz, std::uint64_t n);
  /// world_T_camera at any instant from the window's start up to half an exposure past now_ns()
  /// (beyond now: the last physics state moved on at its velocity and body rates, vibration
  /// exact), for motion blur.
  geometry::Pose exposure_pose(int camera_index, std::int64_t stamp_ns) const;
  void set_camera_effects(const CameraSpec& spec, int i, std::int64_t stamp, std::uint64_t n,
                          render::RenderState& rs);

  Scenario scenario_;
  SimulatorOptions options_;
  std::int64_t dt_ns_;
  std::int64_t end_ns_;
  std::shared_ptr<render::World> world_;
  std::vector<std::unique_ptr<render::OmniRenderer>> omni_;
  std::vector<std::unique_ptr<render::PinholeRenderer>> pinhole_;

  VehicleState state_;
  std::int64_t t_ns_ = 0;
  std::deque<Snapshot> history_;  ///< recent physics states (for latency and interpolation)
  Wind wind_;
  Vibration vibration_;
  ImuBiases imu_;
  OnboardEstimator onboard_;
  Gps gps_;
  PanTilt pantilt_;
  Targets targets_;
  std::optional<ManualPilot> manual_;
  std::optional<WaypointPilot> waypoints_;
  std::optional<HoverPilot> hover_;
  std::optional<double> heading_cmd_rad_;
  std::vector<Stream> streams_;
  std::vector<GaussMarkov> exposure_;
  std::vector<Rng> drop_rng_;
  // Camera effects (sim/camera_effects.h), per camera.
  std::vector<AutoExposure> auto_exposure_;
  std::vector<int> exposure_source_;      ///< the camera whose AE and swing it takes (itself)
  std::vector<double> exposure_control_;  ///< AE x swing of its latest frame
  std::vector<cv::Mat> vignetting_;
  std::int64_t last_onboard_ns_ = 0;
  std::int64_t last_gps_ns_ = 0;
};

}  // namespace vireo::sim
