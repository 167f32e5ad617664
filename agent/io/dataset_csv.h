/// @file
/// The dataset code's own parts, shared by its reader (dataset.cpp), writer (dataset_writer.cpp)
/// and sensor.yaml (sensor_yaml.cpp); not for other libraries: the stream folders of mav0/ and
/// the readers of their data.csv files (docs/datasets.md).
///
/// The readers take a file's text (the camera reader also checks that each image exists) and throw
/// Failure with the file, line and field: "mav0/cam_left/data.csv:7: field 'filename':
/// data/123.png does not exist". DatasetReader::open returns that message as its error. They keep
/// no state between calls: any thread.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/dataset.h"
#include "sensor/frame_source.h"

namespace vireo::io::detail {

namespace fs = std::filesystem;

/// The streams other than cameras, as folders of mav0/.
inline constexpr const char* kTruthDir = "state_groundtruth_estimate0";
inline constexpr const char* kOnboardDir = "state_onboard0";
inline constexpr const char* kPanTiltDir = "pantilt0";
inline constexpr const char* kGpsDir = "gps0";

/// A dataset that cannot be read: the message names the file (and line and field).
struct Failure {
  std::string message;
};

/// "FILE:LINE: field 'FIELD': REASON" (text::yaml's form).
std::string field_message(const fs::path& file, int line, const std::string& field,
                          const std::string& reason);

/// The whole file, or nullopt when it cannot be opened.
std::optional<std::string> read_text(const fs::path& p);

/// A state file (EuRoC's 8, 11 or 17 columns); T is TruthSample or OnboardSample.
template <class T>
std::vector<T> read_states(const fs::path& file, const std::string& text);
std::vector<sensor::PanTiltSample> read_pantilt(const fs::path& file, const std::string& text);
std::vector<sensor::GpsSample> read_gps(const fs::path& file, const std::string& text);
/// A camera's data.csv; every file it names must exist under `data_dir`.
std::vector<FrameRecord> read_camera_csv(const fs::path& file, const std::string& text,
                                         const fs::path& data_dir);

}  // namespace vireo::io::detail
