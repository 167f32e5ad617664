/// @file
/// Datasets in the ASL/EuRoC layout (design.md §3.2, docs/datasets.md):
///
///   DIR/mav0/<camera>/data.csv, data/<stamp_ns>.png, sensor.yaml (Kalibr style; omni adds
///   mask.png) DIR/mav0/state_groundtruth_estimate0/data.csv   truth
///   DIR/mav0/state_onboard0/data.csv                 the vehicle's own IMU/EKF state
///   DIR/mav0/pantilt0/data.csv                       pan-tilt servo positions (optional)
///   DIR/mav0/gps0/data.csv                           GPS fixes (optional, Vireo extension)
///
/// Numbers are written in the shortest form that reads back to the same double, so a dataset
/// replays to exactly the states that were recorded. Reading accepts datasets from other tools
/// (EuRoC's cam0/cam1, missing optional streams, CRLF, spaces after commas) and rejects malformed
/// files at open with the file, line and field: "mav0/cam_left/data.csv:7: field 'filename':
/// data/123.png does not exist".
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "base/result.h"
#include "io/png.h"
#include "sensor/frame_source.h"

namespace vireo::io {

namespace fs = std::filesystem;

/// A sensor.yaml's text for a camera (yaml-cpp emitter).
std::string sensor_yaml(const sensor::CameraInfo& camera);
/// Parses a sensor.yaml; `source` names it in errors; the mask (if any) is not loaded here
/// (its file name is returned in `mask_file`).
struct ParsedSensor {
  sensor::CameraInfo camera;
  std::string mask_file;
};
base::Result<ParsedSensor, std::string> parse_sensor_yaml(const std::string& text,
                                                          const std::string& source);

/// The column headers written (EuRoC's own for the state files).
extern const char* const kCameraCsvHeader;
extern const char* const kStateCsvHeader;
extern const char* const kPanTiltCsvHeader;
extern const char* const kGpsCsvHeader;

struct WriterOptions {
  /// zlib level 1 with the RLE strategy: for noisy camera images it is both faster (about half
  /// the time of level 3) and smaller than the defaults. Lossless either way.
  int png_compression = 1;  ///< zlib level 0..9
  bool png_rle = true;      ///< zlib's Z_RLE strategy
  /// Threads that encode and write the PNGs (the CSV rows are written in order by the caller).
  /// 0 = encode in write() itself. The bytes do not depend on it.
  int encode_threads = 2;
  std::size_t max_queued_frames = 8;  ///< write() waits when this many frames are pending
};

/// Writes a dataset as events arrive; PNG encoding runs on a small pool of threads. Not
/// thread-safe (one thread calls write and close).
class DatasetWriter {
 public:
  /// Creates DIR/mav0 and the camera folders with their sensor.yaml (and mask.png), and the state
  /// files. DIR may exist but must not already hold a mav0 folder.
  static base::Result<std::unique_ptr<DatasetWriter>, std::string> create(
      const fs::path& dir, const std::vector<sensor::CameraInfo>& cameras,
      WriterOptions options = {});
  ~DatasetWriter();

  /// Appends one event; an error (disk full, unknown camera) comes back as text.
  std::optional<std::string> write(const sensor::Event& e);
  /// Flushes and closes every file; further writes fail.
  std::optional<std::string> close();

  std::uint64_t frames_written() const { return frames_; }
  const fs::path& dir() const { return dir_; }

 private:
  DatasetWriter() = default;
  std::ofstream& stream(const std::string& key);
  PngOptions png_options() const;
  void encode_loop();
  std::optional<std::string> take_error();

  fs::path dir_;
  WriterOptions options_;
  std::vector<sensor::CameraInfo> cameras_;
  std::map<std::string, std::ofstream> csv_;
  std::uint64_t frames_ = 0;
  bool closed_ = false;
  // The encoder pool.
  struct Job {
    fs::path file;
    cv::Mat image;
  };
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable cv_work_, cv_space_;
  std::deque<Job> jobs_;
  std::size_t busy_ = 0;
  bool stopping_ = false;
  std::optional<std::string> error_;
};

/// One row of a camera's data.csv.
struct FrameRecord {
  std::int64_t stamp_ns = 0;
  std::string filename;  ///< relative to the camera's data/ folder
};

/// A dataset opened for reading: every CSV and sensor.yaml is read and checked at open; images are
/// read as they are replayed.
class DatasetReader {
 public:
  static base::Result<DatasetReader, std::string> open(const fs::path& dir);

  const fs::path& dir() const { return dir_; }
  /// Cameras in a fixed order: cam_omni, cam_left, cam_right, cam_track, then others by name.
  const std::vector<sensor::CameraInfo>& cameras() const { return cameras_; }
  const std::vector<FrameRecord>& frames(int camera_index) const { return frames_[camera_index]; }
  const std::vector<sensor::TruthSample>& truth() const { return truth_; }
  const std::vector<sensor::OnboardSample>& onboard() const { return onboard_; }
  const std::vector<sensor::PanTiltSample>& pantilt() const { return pantilt_; }
  const std::vector<sensor::GpsSample>& gps() const { return gps_; }
  fs::path image_path(int camera_index, const FrameRecord& r) const;

  /// Every event merged in timestamp order (ties as the simulator orders them: truth, onboard,
  /// gps, pan-tilt, then cameras in the order above); frames with their image loaded.
  /// nullopt at the end or when an image cannot be read (then `error()` says which).
  std::optional<sensor::Event> next();
  const std::string& error() const { return error_; }
  /// First and last stamp over all streams (0, 0 when empty).
  std::pair<std::int64_t, std::int64_t> span_ns() const { return span_; }
  std::size_t frame_count() const;
  /// Restart next() from the beginning.
  void rewind();

 private:
  fs::path dir_;
  std::vector<sensor::CameraInfo> cameras_;
  std::vector<std::vector<FrameRecord>> frames_;
  std::vector<sensor::TruthSample> truth_;
  std::vector<sensor::OnboardSample> onboard_;
  std::vector<sensor::PanTiltSample> pantilt_;
  std::vector<sensor::GpsSample> gps_;
  std::vector<std::size_t> cursor_;  ///< truth, onboard, gps, pantilt, cameras...
  std::pair<std::int64_t, std::int64_t> span_{0, 0};
  std::string error_;
};

/// Shortest text that reads back to the same double.
std::string format_double(double v);

}  // namespace vireo::io
