// Replaying a dataset: DatasetReader opens and checks every CSV and sensor.yaml at open (with
// dataset_csv.cpp's readers and sensor_yaml.cpp), then merges the streams in timestamp order and
// reads each frame's image as it is replayed.
#include "io/dataset.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>

#include "io/dataset_csv.h"
#include "io/jpeg.h"
#include "io/png.h"

namespace vireo::io {

using sensor::CameraInfo;
using sensor::Event;
using sensor::Frame;
using sensor::OnboardSample;
using sensor::TruthSample;

using base::Result;
using detail::Failure;
using detail::field_message;
using detail::kGpsDir;
using detail::kOnboardDir;
using detail::kPanTiltDir;
using detail::kTruthDir;
using detail::read_text;

namespace {

/// Frames may be PNG (what Vireo writes) or JPEG (what many cameras and benchmarks record).
bool is_jpeg_name(const fs::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".jpg" || ext == ".jpeg";
}

const std::array<const char*, 4> kPreferredCameraOrder = {"cam_omni", "cam_left", "cam_right",
                                                          "cam_track"};

struct Cam {
  CameraInfo info;
  std::vector<FrameRecord> frames;
};

// The mask a camera's sensor.yaml names, read against the camera's resolution: a mask's header is
// not trusted with an allocation.
cv::Mat read_mask(const fs::path& folder, const fs::path& yaml_path, const std::string& yaml_text,
                  const std::string& mask_file, const CameraInfo& info) {
  std::error_code ec;
  const fs::path mask_path = folder / mask_file;
  const YAML::Node doc = YAML::Load(yaml_text);
  const int line = doc["mask"].Mark().line + 1;
  if (!fs::is_regular_file(mask_path, ec)) {
    throw Failure{field_message(yaml_path, line, "mask", mask_file + " does not exist")};
  }
  const cv::Size size(info.width, info.height);
  cv::Size claimed;
  cv::Mat mask = read_png(mask_path, nullptr, size, &claimed);
  if (!claimed.empty() && claimed != size) {
    throw Failure{field_message(yaml_path, line, "mask",
                                mask_file + " is " + std::to_string(claimed.width) + "x" +
                                    std::to_string(claimed.height) + ", expected the resolution " +
                                    std::to_string(size.width) + "x" +
                                    std::to_string(size.height))};
  }
  if (mask.type() != CV_8UC1) mask.release();  // a mask is grey
  if (mask.empty()) {
    throw Failure{field_message(yaml_path, line, "mask", mask_file + " is not a readable image")};
  }
  return mask;
}

// One folder of mav0/: its camera (calibration and frame list), or nullopt when it is not a camera.
std::optional<Cam> read_camera(const fs::path& folder) {
  std::error_code ec;
  const std::string name = folder.filename().string();
  const fs::path yaml_path = folder / "sensor.yaml";
  const bool has_images = fs::is_directory(folder / "data", ec);
  if (!fs::is_regular_file(yaml_path, ec)) {
    if (has_images && fs::is_regular_file(folder / "data.csv", ec)) {
      throw Failure{yaml_path.string() + ": missing (a camera folder needs its calibration)"};
    }
    return std::nullopt;  // not a camera (or a stream Vireo does not read)
  }
  const auto text = read_text(yaml_path);
  if (!text) throw Failure{yaml_path.string() + ": cannot read"};
  // Other sensors (imu0, leica0, ...) carry a sensor.yaml too: skip them.
  try {
    const YAML::Node doc = YAML::Load(*text);
    if (doc.IsMap() && doc["sensor_type"] && doc["sensor_type"].IsScalar() &&
        doc["sensor_type"].Scalar() != "camera" && !doc["camera_model"]) {
      return std::nullopt;
    }
  } catch (const YAML::Exception&) {
    // parse_sensor_yaml reports it with the line
  }
  auto parsed = parse_sensor_yaml(*text, yaml_path.string());
  if (!parsed) throw Failure{parsed.error()};
  Cam cam;
  cam.info = parsed->camera;
  cam.info.name = name;
  if (!parsed->mask_file.empty()) {
    cam.info.mask = read_mask(folder, yaml_path, *text, parsed->mask_file, cam.info);
  }
  const fs::path csv = folder / "data.csv";
  const auto csv_text = read_text(csv);
  if (!csv_text) throw Failure{csv.string() + ": missing (each camera lists its frames there)"};
  cam.frames = detail::read_camera_csv(csv, *csv_text, folder / "data");
  return cam;
}

// Every camera folder of mav0/, in kPreferredCameraOrder, then by name.
std::vector<Cam> read_cameras(const fs::path& mav0) {
  std::vector<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(mav0)) {
    if (entry.is_directory()) folders.push_back(entry.path());
  }
  std::sort(folders.begin(), folders.end());
  std::vector<Cam> cams;
  for (const fs::path& folder : folders) {
    const std::string name = folder.filename().string();
    if (name == kTruthDir || name == kOnboardDir || name == kPanTiltDir || name == kGpsDir)
      continue;
    if (auto cam = read_camera(folder)) cams.push_back(std::move(*cam));
  }
  const auto rank = [](const std::string& n) {
    for (std::size_t i = 0; i < kPreferredCameraOrder.size(); ++i) {
      if (n == kPreferredCameraOrder[i]) return static_cast<int>(i);
    }
    return static_cast<int>(kPreferredCameraOrder.size());
  };
  std::stable_sort(cams.begin(), cams.end(), [&](const Cam& a, const Cam& b) {
    return rank(a.info.name) < rank(b.info.name);
  });
  return cams;
}

// mav0/FOLDER/data.csv's path and text; nullopt when the (optional) stream is not there.
std::optional<std::pair<fs::path, std::string>> optional_text(const fs::path& mav0,
                                                              const char* folder) {
  std::error_code ec;
  const fs::path p = mav0 / folder / "data.csv";
  if (!fs::exists(p, ec)) return std::nullopt;
  auto t = read_text(p);
  if (!t) throw Failure{p.string() + ": cannot read"};
  return std::make_pair(p, *t);
}

// The first and last stamp over streams (each sorted by stamp), {0, 0} when all are empty.
struct Span {
  std::pair<std::int64_t, std::int64_t> ns{0, 0};
  bool any = false;

  template <class V>
  void add(const V& v) {
    if (v.empty()) return;
    const std::int64_t a = v.front().stamp_ns, b = v.back().stamp_ns;
    if (!any) ns = {a, b};
    ns = {std::min(ns.first, a), std::max(ns.second, b)};
    any = true;
  }
};

}  // namespace

Result<DatasetReader, std::string> DatasetReader::open(const fs::path& dir) {
  DatasetReader r;
  r.dir_ = dir;
  const fs::path mav0 = dir / "mav0";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return dir.string() + ": no such directory";
  if (!fs::is_directory(mav0, ec))
    return dir.string() + ": no mav0 folder (not an ASL/EuRoC dataset)";
  try {
    std::vector<Cam> cams = read_cameras(mav0);
    if (cams.empty()) {
      return mav0.string() + ": no camera folders (mav0/<name>/sensor.yaml with camera_model)";
    }
    for (Cam& c : cams) {
      r.cameras_.push_back(std::move(c.info));
      r.frames_.push_back(std::move(c.frames));
    }
    if (auto t = optional_text(mav0, kTruthDir))
      r.truth_ = detail::read_states<TruthSample>(t->first, t->second);
    if (auto t = optional_text(mav0, kOnboardDir))
      r.onboard_ = detail::read_states<OnboardSample>(t->first, t->second);
    if (auto t = optional_text(mav0, kPanTiltDir))
      r.pantilt_ = detail::read_pantilt(t->first, t->second);
    if (auto t = optional_text(mav0, kGpsDir)) r.gps_ = detail::read_gps(t->first, t->second);
  } catch (const Failure& f) {
    return f.message;
  } catch (const fs::filesystem_error& e) {
    return std::string(e.what());
  }
  Span span;
  span.add(r.truth_);
  span.add(r.onboard_);
  span.add(r.gps_);
  span.add(r.pantilt_);
  for (const auto& f : r.frames_) span.add(f);
  r.span_ = span.ns;
  r.rewind();
  return r;
}

void DatasetReader::rewind() {
  cursor_.assign(4 + cameras_.size(), 0);
  error_.clear();
}

std::size_t DatasetReader::frame_count() const {
  std::size_t n = 0;
  for (const auto& f : frames_) n += f.size();
  return n;
}

fs::path DatasetReader::image_path(int i, const FrameRecord& r) const {
  return dir_ / "mav0" / cameras_[i].name / "data" / r.filename;
}

std::optional<Event> DatasetReader::next() {
  if (!error_.empty()) return std::nullopt;
  // Streams: 0 truth, 1 onboard, 2 gps, 3 pan-tilt, 4.. cameras.
  const auto stamp_at = [&](std::size_t s) -> std::optional<std::int64_t> {
    const std::size_t c = cursor_[s];
    switch (s) {
      case 0:
        return c < truth_.size() ? std::optional(truth_[c].stamp_ns) : std::nullopt;
      case 1:
        return c < onboard_.size() ? std::optional(onboard_[c].stamp_ns) : std::nullopt;
      case 2:
        return c < gps_.size() ? std::optional(gps_[c].stamp_ns) : std::nullopt;
      case 3:
        return c < pantilt_.size() ? std::optional(pantilt_[c].stamp_ns) : std::nullopt;
      default:
        return c < frames_[s - 4].size() ? std::optional(frames_[s - 4][c].stamp_ns) : std::nullopt;
    }
  };
  std::optional<std::size_t> best;
  std::int64_t best_stamp = 0;
  for (std::size_t s = 0; s < cursor_.size(); ++s) {
    const auto t = stamp_at(s);
    if (t && (!best || *t < best_stamp)) {
      best = s;
      best_stamp = *t;
    }
  }
  if (!best) return std::nullopt;
  const std::size_t s = *best;
  const std::size_t c = cursor_[s]++;
  switch (s) {
    case 0:
      return truth_[c];
    case 1:
      return onboard_[c];
    case 2:
      return gps_[c];
    case 3:
      return pantilt_[c];
    default:
      break;
  }
  const int cam = static_cast<int>(s - 4);
  const FrameRecord& rec = frames_[cam][c];
  Frame f;
  f.camera = cameras_[cam].name;
  f.camera_index = cam;
  f.stamp_ns = rec.stamp_ns;
  f.sequence = c;
  const fs::path p = image_path(cam, rec);
  // Read against sensor.yaml's resolution, so a header claiming 100000 x 100000 is refused
  // before its pixels are allocated, and the loops only ever see frames of the camera's size.
  // A bad frame ends the replay (as an unreadable one does): skipping it would leave the
  // estimates without the row the frame is owed (design.md §3.1).
  const cv::Size size(cameras_[cam].width, cameras_[cam].height);
  cv::Size claimed;
  std::string why;
  f.image =
      is_jpeg_name(p) ? read_jpeg(p, &why, size, &claimed) : read_png(p, &why, size, &claimed);
  if (f.image.empty()) {
    if (!claimed.empty() && claimed != size) {
      error_ = p.string() + ": " + std::to_string(claimed.width) + "x" +
               std::to_string(claimed.height) + ", sensor.yaml says " + std::to_string(size.width) +
               "x" + std::to_string(size.height);
    } else {
      error_ = p.string() + ": not a readable image (" + why + ")";
    }
    return std::nullopt;
  }
  return f;
}

}  // namespace vireo::io
