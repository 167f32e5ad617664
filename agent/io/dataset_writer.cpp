// Recording a dataset (--record-dataset): the CSV rows in the caller's order, the PNGs encoded and
// written by a small pool of threads (dataset.h, DatasetWriter).
#include <fstream>
#include <string>
#include <utility>

#include "io/dataset.h"
#include "io/dataset_csv.h"
#include "io/png.h"

namespace vireo::io {

using sensor::CameraInfo;
using sensor::Event;
using sensor::Frame;
using sensor::GpsSample;
using sensor::OnboardSample;
using sensor::PanTiltSample;
using sensor::StateSample;
using sensor::TruthSample;

using base::Result;
using detail::kGpsDir;
using detail::kOnboardDir;
using detail::kPanTiltDir;
using detail::kTruthDir;

const char* const kCameraCsvHeader = "#timestamp [ns],filename";
const char* const kStateCsvHeader =
    "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
    "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
    "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], "
    "b_a_RS_S_z [m s^-2]";
const char* const kPanTiltCsvHeader =
    "#timestamp [ns],pan [rad],tilt [rad],pan_cmd [0..255],tilt_cmd [0..255]";
const char* const kGpsCsvHeader =
    "#timestamp [ns],p_x [m],p_y [m],p_z [m],v_x [m s^-1],v_y [m s^-1],v_z [m s^-1]";

Result<std::unique_ptr<DatasetWriter>, std::string> DatasetWriter::create(
    const fs::path& dir, const std::vector<CameraInfo>& cameras, WriterOptions options) {
  std::unique_ptr<DatasetWriter> w(new DatasetWriter());
  w->dir_ = dir;
  w->options_ = options;
  w->cameras_ = cameras;
  const fs::path mav0 = dir / "mav0";
  std::error_code ec;
  if (fs::exists(mav0, ec)) {
    return mav0.string() + " already exists: record into a new directory";
  }
  for (const CameraInfo& c : cameras) {
    const fs::path cam = mav0 / c.name;
    fs::create_directories(cam / "data", ec);
    if (ec) return cam.string() + ": cannot create: " + ec.message();
    {
      std::ofstream y(cam / "sensor.yaml", std::ios::binary);
      y << sensor_yaml(c);
      if (!y) return (cam / "sensor.yaml").string() + ": cannot write";
    }
    if (!c.mask.empty()) {
      const std::string failed = write_png(cam / "mask.png", c.mask, w->png_options());
      if (!failed.empty()) return (cam / "mask.png").string() + ": " + failed;
    }
    std::ofstream& csv = w->stream(c.name);
    if (!csv) return (cam / "data.csv").string() + ": cannot write";
  }
  for (int i = 0; i < options.encode_threads; ++i) {
    w->workers_.emplace_back([p = w.get()] { p->encode_loop(); });
  }
  return w;
}

DatasetWriter::~DatasetWriter() {
  close();
}

PngOptions DatasetWriter::png_options() const {
  return {options_.png_compression, options_.png_rle};
}

void DatasetWriter::encode_loop() {
  const PngOptions params = png_options();
  std::unique_lock lock(mutex_);
  for (;;) {
    cv_work_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
    if (jobs_.empty()) return;  // stopping and drained
    Job job = std::move(jobs_.front());
    jobs_.pop_front();
    ++busy_;
    lock.unlock();
    std::string failed;
    try {  // an exception out of a pool thread would end the process
      failed = write_png(job.file, job.image, params);
    } catch (const std::exception& e) {
      failed = e.what();
    }
    lock.lock();
    --busy_;
    if (!failed.empty() && !error_) error_ = job.file.string() + ": " + failed;
    cv_space_.notify_all();
  }
}

std::optional<std::string> DatasetWriter::take_error() {
  std::lock_guard lock(mutex_);
  return error_;
}

std::ofstream& DatasetWriter::stream(const std::string& key) {
  auto it = csv_.find(key);
  if (it != csv_.end()) return it->second;
  const fs::path folder = dir_ / "mav0" / key;
  std::error_code ec;
  fs::create_directories(folder, ec);
  std::ofstream& out = csv_[key];
  out.open(folder / "data.csv", std::ios::binary);
  const bool camera = camera_index(cameras_, key) >= 0;
  out << (camera               ? kCameraCsvHeader
          : key == kPanTiltDir ? kPanTiltCsvHeader
          : key == kGpsDir     ? kGpsCsvHeader
                               : kStateCsvHeader)
      << '\n';
  return out;
}

namespace {

void put(std::ostream& o, double v) {
  o << ',' << format_double(v);
}

void put_state(std::ostream& o, const StateSample& s) {
  o << s.stamp_ns;
  for (int i = 0; i < 3; ++i) put(o, s.world_p_m[i]);
  put(o, s.world_q_body.w());
  put(o, s.world_q_body.x());
  put(o, s.world_q_body.y());
  put(o, s.world_q_body.z());
  for (int i = 0; i < 3; ++i) put(o, s.world_v_mps[i]);
  for (int i = 0; i < 3; ++i) put(o, s.gyro_bias_radps[i]);
  for (int i = 0; i < 3; ++i) put(o, s.accel_bias_mps2[i]);
  o << '\n';
}

}  // namespace

std::optional<std::string> DatasetWriter::write(const Event& e) {
  if (closed_) return std::string("dataset writer: already closed");
  if (const Frame* f = std::get_if<Frame>(&e)) {
    if (camera_index(cameras_, f->camera) < 0) {
      return "dataset writer: frame from unknown camera '" + f->camera + "'";
    }
    const std::string name = std::to_string(f->stamp_ns) + ".png";
    const fs::path file = dir_ / "mav0" / f->camera / "data" / name;
    if (f->image.empty()) return file.string() + ": empty image";
    if (workers_.empty()) {
      const std::string failed = write_png(file, f->image, png_options());
      if (!failed.empty()) return file.string() + ": " + failed;
    } else {
      std::unique_lock lock(mutex_);
      if (error_) return error_;
      cv_space_.wait(lock, [&] { return jobs_.size() < options_.max_queued_frames; });
      jobs_.push_back({file, f->image});
      cv_work_.notify_one();
    }
    std::ofstream& o = stream(f->camera);
    o << f->stamp_ns << ',' << name << '\n';
    ++frames_;
    if (!o) return (dir_ / "mav0" / f->camera / "data.csv").string() + ": write failed";
    return std::nullopt;
  }
  std::ofstream* o = nullptr;
  if (const auto* t = std::get_if<TruthSample>(&e)) {
    o = &stream(kTruthDir);
    put_state(*o, *t);
  } else if (const auto* s = std::get_if<OnboardSample>(&e)) {
    o = &stream(kOnboardDir);
    put_state(*o, *s);
  } else if (const auto* p = std::get_if<PanTiltSample>(&e)) {
    o = &stream(kPanTiltDir);
    *o << p->stamp_ns;
    put(*o, p->pan_rad);
    put(*o, p->tilt_rad);
    put(*o, p->pan_cmd);
    put(*o, p->tilt_cmd);
    *o << '\n';
  } else if (const auto* g = std::get_if<GpsSample>(&e)) {
    o = &stream(kGpsDir);
    *o << g->stamp_ns;
    for (int i = 0; i < 3; ++i) put(*o, g->world_p_m[i]);
    for (int i = 0; i < 3; ++i) put(*o, g->world_v_mps[i]);
    *o << '\n';
  }
  if (o && !*o) return "dataset writer: write failed under " + (dir_ / "mav0").string();
  return std::nullopt;
}

std::optional<std::string> DatasetWriter::close() {
  if (closed_) return std::nullopt;
  closed_ = true;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  cv_work_.notify_all();
  for (auto& t : workers_) t.join();
  workers_.clear();
  std::optional<std::string> err = take_error();
  for (auto& [key, o] : csv_) {
    o.close();
    if (!o && !err) err = (dir_ / "mav0" / key / "data.csv").string() + ": write failed";
  }
  return err;
}

}  // namespace vireo::io
