/// @file
/// The simulator as a FrameSource, one source among the dataset and the cameras (io/sources.h):
/// its cameras described as sensor.yaml would (CameraInfo), its events as the loops take them,
/// and the tracking controllers' commands taken as actuators. Scenarios are found by name here.
///
/// Thread-safety: as sensor::FrameSource; the Actuators methods from any thread.
#pragma once

#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "base/result.h"
#include "sensor/frame_source.h"
#include "sim/scenario.h"
#include "sim/simulator.h"

namespace vireo::sim {

/// CameraInfo (sensor.yaml) of a simulated camera; `mask` is the omni renderer's.
sensor::CameraInfo camera_info(const CameraSpec& spec, const PanTiltParams& pantilt,
                               const cv::Mat& mask);

/// The simulator behind the FrameSource interface; also the Actuators.
class SimulatorSource : public sensor::FrameSource, public sensor::Actuators {
 public:
  SimulatorSource(const Scenario& scenario, const SimulatorOptions& options);

  const std::vector<sensor::CameraInfo>& cameras() const override { return cameras_; }
  std::optional<sensor::Event> next() override;
  sensor::Actuators* actuators() override { return this; }
  std::optional<std::pair<std::int64_t, std::int64_t>> span_ns() const override;
  std::string description() const override;

  void command_pantilt(double pan_cmd, double tilt_cmd) override;
  void command_heading(double yaw_rad) override;
  void release_heading() override;

  /// For tests and tools (same thread as next()).
  Simulator& simulator() { return sim_; }

 private:
  Simulator sim_;
  SimulatorOptions options_;
  std::vector<sensor::CameraInfo> cameras_;
  std::mutex mutex_;
  std::optional<std::pair<double, double>> pantilt_cmd_;
  std::optional<std::optional<double>> heading_cmd_;  ///< set: hold; set to nullopt: release
};

/// Loads a scenario by name from `dir` (NAME.yaml) or from a path ending in .yaml.
base::Result<Scenario, std::string> load_scenario(const std::string& name_or_path,
                                                  const std::filesystem::path& dir);
/// The scenario names in `dir` (file names without .yaml), sorted.
std::vector<std::string> scenario_names(const std::filesystem::path& dir);

}  // namespace vireo::sim
