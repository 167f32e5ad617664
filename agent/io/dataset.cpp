#include "io/dataset.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "io/jpeg.h"
#include "io/png.h"
#include "text/yaml_fields.h"

namespace vireo::io {

using base::Result;
using sensor::CameraInfo;
using sensor::Event;
using sensor::Frame;
using sensor::GpsSample;
using sensor::OnboardSample;
using sensor::PanTiltMount;
using sensor::PanTiltSample;
using sensor::StateSample;
using sensor::TruthSample;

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

namespace {

/// Frames may be PNG (what Vireo writes) or JPEG (what many cameras and benchmarks record).
bool is_jpeg_name(const fs::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".jpg" || ext == ".jpeg";
}

constexpr const char* kTruthDir = "state_groundtruth_estimate0";
constexpr const char* kOnboardDir = "state_onboard0";
constexpr const char* kPanTiltDir = "pantilt0";
constexpr const char* kGpsDir = "gps0";
const std::array<const char*, 4> kPreferredCameraOrder = {"cam_omni", "cam_left", "cam_right",
                                                          "cam_track"};

const char* const kStateColumns[] = {
    "timestamp",  "p_RS_R_x",   "p_RS_R_y",   "p_RS_R_z",   "q_RS_w",    "q_RS_x",
    "q_RS_y",     "q_RS_z",     "v_RS_R_x",   "v_RS_R_y",   "v_RS_R_z",  "b_w_RS_S_x",
    "b_w_RS_S_y", "b_w_RS_S_z", "b_a_RS_S_x", "b_a_RS_S_y", "b_a_RS_S_z"};
const char* const kPanTiltColumns[] = {"timestamp", "pan", "tilt", "pan_cmd", "tilt_cmd"};
const char* const kGpsColumns[] = {"timestamp", "p_x", "p_y", "p_z", "v_x", "v_y", "v_z"};
const char* const kCameraColumns[] = {"timestamp", "filename"};

/// The longest side a sensor.yaml may give (its pixel count is capped by kMaxImagePixels too).
constexpr int kMaxSensorSidePx = 16384;

struct Failure {
  std::string message;
};

std::string message(const fs::path& file, int line, const std::string& field,
                    const std::string& reason) {
  return text::yaml::field_message(file.string(), line, field, reason);
}

std::optional<std::string> read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return std::string(s);
}

// A CSV file: rows of trimmed cells with their line numbers; '#' lines and blank lines skipped.
struct CsvRow {
  int line;
  std::vector<std::string> cells;
};

std::vector<CsvRow> read_csv(const std::string& text) {
  std::vector<CsvRow> rows;
  int line = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    ++line;
    const std::string l = trim(std::string_view(text).substr(pos, end - pos));
    pos = end + 1;
    if (l.empty() || l[0] == '#') {
      if (end == text.size()) break;
      continue;
    }
    CsvRow row{line, {}};
    std::size_t a = 0;
    for (;;) {
      const std::size_t b = l.find(',', a);
      row.cells.push_back(trim(std::string_view(l).substr(a, b == std::string::npos ? b : b - a)));
      if (b == std::string::npos) break;
      a = b + 1;
    }
    rows.push_back(std::move(row));
    if (end == text.size()) break;
  }
  return rows;
}

class CsvChecker {
 public:
  CsvChecker(fs::path file, const char* const* columns, std::size_t ncolumns,
             std::vector<std::size_t> allowed_counts)
      : file_(std::move(file)),
        columns_(columns, columns + ncolumns),
        allowed_(std::move(allowed_counts)) {}

  void check_count(const CsvRow& r) const {
    const std::size_t n = r.cells.size();
    if (std::find(allowed_.begin(), allowed_.end(), n) != allowed_.end()) return;
    std::size_t want = allowed_.back();
    for (std::size_t a : allowed_) {
      if (a > n) {
        want = a;
        break;
      }
    }
    if (n < want) {
      throw Failure{message(
          file_, r.line, columns_[n],
          "missing (row has " + std::to_string(n) + " columns, expected " + counts() + ")")};
    }
    throw Failure{message(file_, r.line, "",
                          "row has " + std::to_string(n) + " columns, expected " + counts())};
  }

  std::int64_t stamp(const CsvRow& r) {
    const std::string& s = r.cells[0];
    std::int64_t v = 0;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc{} || p != s.data() + s.size() || s.empty()) {
      throw Failure{
          message(file_, r.line, "timestamp", "expected an integer (ns), got '" + s + "'")};
    }
    if (v < 0) throw Failure{message(file_, r.line, "timestamp", "negative: " + s)};
    if (have_prev_ && v <= prev_) {
      throw Failure{message(file_, r.line, "timestamp",
                            s + " is not after the previous row's " + std::to_string(prev_))};
    }
    prev_ = v;
    have_prev_ = true;
    return v;
  }

  double number(const CsvRow& r, std::size_t i) const {
    const std::string& s = r.cells[i];
    double v = 0;
    const char* b = s.data();
    const char* e = b + s.size();
    if (b != e && *b == '+') ++b;
    const auto [p, ec] = std::from_chars(b, e, v);
    if (s.empty() || ec != std::errc{} || p != e || !std::isfinite(v)) {
      throw Failure{message(file_, r.line, columns_[i], "expected a number, got '" + s + "'")};
    }
    return v;
  }

  const fs::path& file() const { return file_; }

 private:
  std::string counts() const {
    std::string s;
    for (std::size_t i = 0; i < allowed_.size(); ++i) {
      if (i) s += i + 1 == allowed_.size() ? " or " : ", ";
      s += std::to_string(allowed_[i]);
    }
    return s;
  }

  fs::path file_;
  std::vector<std::string> columns_;
  std::vector<std::size_t> allowed_;
  std::int64_t prev_ = 0;
  bool have_prev_ = false;
};

template <class T>
std::vector<T> read_states(const fs::path& file, const std::string& text) {
  CsvChecker c(file, kStateColumns, 17, {8, 11, 17});
  std::vector<T> out;
  for (const CsvRow& r : read_csv(text)) {
    c.check_count(r);
    T s;
    s.stamp_ns = c.stamp(r);
    s.world_p_m = {c.number(r, 1), c.number(r, 2), c.number(r, 3)};
    s.world_q_body = geometry::Quat(c.number(r, 4), c.number(r, 5), c.number(r, 6), c.number(r, 7));
    const double n = s.world_q_body.norm();
    if (std::abs(n - 1) > 1e-3) {
      throw Failure{
          message(file, r.line, "q_RS_w",
                  "quaternion (w, x, y, z) has norm " + format_double(n) + ", expected 1")};
    }
    if (r.cells.size() >= 11) s.world_v_mps = {c.number(r, 8), c.number(r, 9), c.number(r, 10)};
    if (r.cells.size() >= 17) {
      s.gyro_bias_radps = {c.number(r, 11), c.number(r, 12), c.number(r, 13)};
      s.accel_bias_mps2 = {c.number(r, 14), c.number(r, 15), c.number(r, 16)};
    }
    out.push_back(s);
  }
  return out;
}

std::vector<PanTiltSample> read_pantilt(const fs::path& file, const std::string& text) {
  CsvChecker c(file, kPanTiltColumns, 5, {3, 5});
  std::vector<PanTiltSample> out;
  for (const CsvRow& r : read_csv(text)) {
    c.check_count(r);
    PanTiltSample s;
    s.stamp_ns = c.stamp(r);
    s.pan_rad = c.number(r, 1);
    s.tilt_rad = c.number(r, 2);
    if (r.cells.size() == 5) {
      s.pan_cmd = c.number(r, 3);
      s.tilt_cmd = c.number(r, 4);
    }
    out.push_back(s);
  }
  return out;
}

std::vector<GpsSample> read_gps(const fs::path& file, const std::string& text) {
  CsvChecker c(file, kGpsColumns, 7, {4, 7});
  std::vector<GpsSample> out;
  for (const CsvRow& r : read_csv(text)) {
    c.check_count(r);
    GpsSample s;
    s.stamp_ns = c.stamp(r);
    s.world_p_m = {c.number(r, 1), c.number(r, 2), c.number(r, 3)};
    if (r.cells.size() == 7) s.world_v_mps = {c.number(r, 4), c.number(r, 5), c.number(r, 6)};
    out.push_back(s);
  }
  return out;
}

// Why a data.csv file name is refused, or "". Names stay inside the camera's data/ folder:
// "/etc/x" or "../../x" would read (and --record-dataset copy) any file the agent can read.
std::string filename_problem(const std::string& name) {
  std::string shown;  // control characters (a NUL would cut the path short) as \xNN
  bool control = false;
  for (const char ch : name) {
    const auto u = static_cast<unsigned char>(ch);
    if (u < 0x20 || u == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", u);
      shown += hex;
      control = true;
    } else {
      shown += ch;
    }
  }
  if (control) return shown + " has a control character";
  if (name.find('\\') != std::string::npos) return name + " has a backslash (the separator is /)";
  const fs::path p(name);
  if (p.is_absolute()) return name + " is an absolute path (names are relative to data/)";
  for (const fs::path& part : p) {
    if (part == "..") return name + " climbs out of data/ (..)";
  }
  return {};
}

std::vector<FrameRecord> read_camera_csv(const fs::path& file, const std::string& text,
                                         const fs::path& data_dir) {
  CsvChecker c(file, kCameraColumns, 2, {2});
  std::vector<FrameRecord> out;
  for (const CsvRow& r : read_csv(text)) {
    c.check_count(r);
    FrameRecord f;
    f.stamp_ns = c.stamp(r);
    f.filename = r.cells[1];
    if (f.filename.empty()) throw Failure{message(file, r.line, "filename", "empty")};
    if (std::string why = filename_problem(f.filename); !why.empty()) {
      throw Failure{message(file, r.line, "filename", why)};
    }
    std::error_code ec;
    if (!fs::is_regular_file(data_dir / f.filename, ec)) {
      throw Failure{message(file, r.line, "filename", "data/" + f.filename + " does not exist")};
    }
    out.push_back(std::move(f));
  }
  return out;
}

// --- sensor.yaml ---------------------------------------------------------------------------------

void emit_numbers(YAML::Emitter& out, const std::vector<double>& v) {
  out << YAML::Flow << YAML::BeginSeq;
  for (double x : v) out << format_double(x);
  out << YAML::EndSeq;
}

std::vector<double> pose_data(const geometry::Pose& T) {
  std::vector<double> d;
  const Eigen::Matrix4d M = T.matrix();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) d.push_back(M(r, c) == 0 ? 0.0 : M(r, c));  // no "-0"
  }
  return d;
}

void emit_pose(YAML::Emitter& out, const char* key, const geometry::Pose& T) {
  out << YAML::Key << key << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "cols" << YAML::Value << 4;
  out << YAML::Key << "rows" << YAML::Value << 4;
  out << YAML::Key << "data" << YAML::Value;
  emit_numbers(out, pose_data(T));
  out << YAML::EndMap;
}

geometry::Pose parse_pose(text::yaml::Map& parent, const std::string& key) {
  if (!parent.has(key)) parent.fail(key, "missing");
  text::yaml::Map m = parent.map(key);
  if (m.has("cols") && m.integer("cols") != 4) m.fail("cols", "expected 4");
  if (m.has("rows") && m.integer("rows") != 4) m.fail("rows", "expected 4");
  const std::vector<double> d = m.numbers("data", 16);
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) M(r, c) = d[4 * r + c];
  }
  if (std::abs(M(3, 0)) > 1e-9 || std::abs(M(3, 1)) > 1e-9 || std::abs(M(3, 2)) > 1e-9 ||
      std::abs(M(3, 3) - 1) > 1e-9) {
    m.fail("data", "last row must be [0, 0, 0, 1]");
  }
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      R.determinant() < 0) {
    m.fail("data", "the rotation part is not a rotation (orthonormal, determinant +1)");
  }
  geometry::Pose T = geometry::Pose::Identity();
  T.matrix() = M;
  return T;
}

}  // namespace

std::string format_double(double v) {
  std::array<char, 32> buf;
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

std::string sensor_yaml(const CameraInfo& cam) {
  YAML::Emitter out;
  out << YAML::Comment("General sensor definitions (Kalibr/EuRoC style, written by Vireo).");
  out << YAML::Newline;
  out << YAML::BeginMap;
  out << YAML::Key << "sensor_type" << YAML::Value << "camera";
  out << YAML::Key << "comment" << YAML::Value << (cam.comment.empty() ? cam.name : cam.comment);
  out << YAML::Newline
      << YAML::Comment("Sensor extrinsics wrt. the body frame (FRD): body_T_sensor.");
  emit_pose(out, "T_BS", cam.body_T_sensor);
  out << YAML::Newline << YAML::Comment("Camera specific definitions.");
  out << YAML::Key << "rate_hz" << YAML::Value << format_double(cam.rate_hz);
  out << YAML::Key << "resolution" << YAML::Value << YAML::Flow << YAML::BeginSeq << cam.width
      << cam.height << YAML::EndSeq;
  const bool omni = cam.model == CameraInfo::Model::omni;
  out << YAML::Key << "camera_model" << YAML::Value << (omni ? "omni" : "pinhole");
  out << YAML::Key << "intrinsics" << YAML::Value;
  emit_numbers(out, cam.intrinsics);
  out << YAML::Comment(omni ? "xi, fu, fv, cu, cv" : "fu, fv, cu, cv");
  out << YAML::Key << "distortion_model" << YAML::Value << cam.distortion_model;
  out << YAML::Key << "distortion_coefficients" << YAML::Value;
  emit_numbers(out, cam.distortion_coefficients);
  out << YAML::Comment("k1, k2, p1, p2");
  if (!cam.mask.empty()) {
    out << YAML::Key << "mask" << YAML::Value << "mask.png";
    out << YAML::Comment("non-zero = usable pixel");
  }
  if (cam.pantilt) {
    const PanTiltMount& m = *cam.pantilt;
    out << YAML::Newline
        << YAML::Comment(
               "Vireo: on the pan-tilt platform. T_BS above holds at pan = tilt = 0; at "
               "the angles of pantilt0/data.csv, T_BS = T_B_platform * Rz(pan) * "
               "Ry(-tilt) * T_platform_S.");
    out << YAML::Key << "pantilt" << YAML::Value << YAML::BeginMap;
    emit_pose(out, "T_B_platform", m.body_T_platform);
    emit_pose(out, "T_platform_S", m.platform_T_camera);
    out << YAML::Key << "pan_range_rad" << YAML::Value;
    emit_numbers(out, {m.pan_min_rad, m.pan_max_rad});
    out << YAML::Key << "tilt_range_rad" << YAML::Value;
    emit_numbers(out, {m.tilt_min_rad, m.tilt_max_rad});
    out << YAML::Key << "stream" << YAML::Value << kPanTiltDir;
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

Result<ParsedSensor, std::string> parse_sensor_yaml(const std::string& text,
                                                    const std::string& source) {
  using text::yaml::Map;
  try {
    Map m(text::yaml::load_document(text, source), source, "");
    ParsedSensor out;
    CameraInfo& c = out.camera;
    if (m.has("sensor_type") && m.text("sensor_type") != "camera") {
      m.fail("sensor_type", "expected camera, got '" + m.text("sensor_type") + "'");
    }
    c.comment = m.text("comment", "");
    c.body_T_sensor = parse_pose(m, "T_BS");
    c.rate_hz = m.number("rate_hz");
    if (!(c.rate_hz > 0)) m.fail("rate_hz", "must be positive");
    // Checked as doubles: casting 1e20 or -1e20 to int first is undefined behaviour.
    const std::vector<double> res = m.numbers("resolution", 2);
    for (int i = 0; i < 2; ++i) {
      if (!(res[i] >= 1 && res[i] <= kMaxSensorSidePx && res[i] == std::floor(res[i]))) {
        m.fail("resolution", std::string(i == 0 ? "width" : "height") +
                                 " must be a whole number of pixels in 1.." +
                                 std::to_string(kMaxSensorSidePx) + ", got '" +
                                 m.node("resolution")[i].Scalar() + "'");
      }
    }
    c.width = static_cast<int>(res[0]);
    c.height = static_cast<int>(res[1]);
    if (static_cast<double>(c.width) * c.height > kMaxImagePixels) {
      m.fail("resolution",
             std::to_string(c.width) + "x" + std::to_string(c.height) + " is larger than 64 Mpx");
    }
    const std::string model = m.text("camera_model");
    if (model == "pinhole") {
      c.model = CameraInfo::Model::pinhole;
    } else if (model == "omni") {
      c.model = CameraInfo::Model::omni;
    } else {
      m.fail("camera_model", "unsupported '" + model + "' (Vireo reads pinhole and omni)");
    }
    const int n = c.model == CameraInfo::Model::omni ? 5 : 4;
    c.intrinsics = m.numbers("intrinsics", -1);
    if (static_cast<int>(c.intrinsics.size()) != n) {
      m.fail("intrinsics", "expected " + std::to_string(n) + " numbers (" +
                               (n == 5 ? "xi, fu, fv, cu, cv" : "fu, fv, cu, cv") + ") for " +
                               model + ", got " + std::to_string(c.intrinsics.size()));
    }
    const int fu = n == 5 ? 1 : 0;
    if (c.intrinsics[fu] == 0 || c.intrinsics[fu + 1] == 0)
      m.fail("intrinsics", "a focal length is 0");
    if (c.model == CameraInfo::Model::pinhole && (c.intrinsics[0] < 0 || c.intrinsics[1] < 0)) {
      m.fail("intrinsics", "pinhole focal lengths must be positive");
    }
    c.distortion_model = m.text("distortion_model", "radial-tangential");
    if (c.distortion_model == "radtan") c.distortion_model = "radial-tangential";
    if (c.distortion_model == "none") {
      c.distortion_coefficients = {0, 0, 0, 0};
      m.node("distortion_coefficients");
    } else if (c.distortion_model == "radial-tangential") {
      c.distortion_coefficients = m.has("distortion_coefficients")
                                      ? m.numbers("distortion_coefficients", 4)
                                      : std::vector<double>{0, 0, 0, 0};
    } else {
      m.fail("distortion_model",
             "unsupported '" + c.distortion_model + "' (Vireo reads radial-tangential and none)");
    }
    out.mask_file = m.text("mask", "");
    if (auto p = m.map_if("pantilt")) {
      PanTiltMount mount;
      mount.body_T_platform = parse_pose(*p, "T_B_platform");
      mount.platform_T_camera = parse_pose(*p, "T_platform_S");
      const auto pan = p->numbers("pan_range_rad", 2);
      const auto tilt = p->numbers("tilt_range_rad", 2);
      mount.pan_min_rad = pan[0];
      mount.pan_max_rad = pan[1];
      mount.tilt_min_rad = tilt[0];
      mount.tilt_max_rad = tilt[1];
      c.pantilt = mount;
    }
    return out;
  } catch (const text::yaml::FieldError& e) {
    return std::string(e.what());
  }
}

// --- writer
// ---------------------------------------------------------------------------------------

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

// --- reader
// ---------------------------------------------------------------------------------------

Result<DatasetReader, std::string> DatasetReader::open(const fs::path& dir) {
  DatasetReader r;
  r.dir_ = dir;
  const fs::path mav0 = dir / "mav0";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return dir.string() + ": no such directory";
  if (!fs::is_directory(mav0, ec))
    return dir.string() + ": no mav0 folder (not an ASL/EuRoC dataset)";
  try {
    std::vector<fs::path> folders;
    for (const auto& entry : fs::directory_iterator(mav0)) {
      if (entry.is_directory()) folders.push_back(entry.path());
    }
    std::sort(folders.begin(), folders.end());
    struct Cam {
      CameraInfo info;
      std::vector<FrameRecord> frames;
    };
    std::vector<Cam> cams;
    for (const fs::path& folder : folders) {
      const std::string name = folder.filename().string();
      if (name == kTruthDir || name == kOnboardDir || name == kPanTiltDir || name == kGpsDir)
        continue;
      const fs::path yaml_path = folder / "sensor.yaml";
      const bool has_images = fs::is_directory(folder / "data", ec);
      if (!fs::is_regular_file(yaml_path, ec)) {
        if (has_images && fs::is_regular_file(folder / "data.csv", ec)) {
          throw Failure{yaml_path.string() + ": missing (a camera folder needs its calibration)"};
        }
        continue;  // not a camera (or a stream Vireo does not read)
      }
      const auto text = read_text(yaml_path);
      if (!text) throw Failure{yaml_path.string() + ": cannot read"};
      // Other sensors (imu0, leica0, ...) carry a sensor.yaml too: skip them.
      try {
        const YAML::Node doc = YAML::Load(*text);
        if (doc.IsMap() && doc["sensor_type"] && doc["sensor_type"].IsScalar() &&
            doc["sensor_type"].Scalar() != "camera" && !doc["camera_model"]) {
          continue;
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
        const fs::path mask_path = folder / parsed->mask_file;
        const YAML::Node doc = YAML::Load(*text);
        const int line = doc["mask"].Mark().line + 1;
        if (!fs::is_regular_file(mask_path, ec)) {
          throw Failure{message(yaml_path, line, "mask", parsed->mask_file + " does not exist")};
        }
        // Read against the resolution: a mask's header is not trusted with an allocation.
        const cv::Size size(cam.info.width, cam.info.height);
        cv::Size claimed;
        cam.info.mask = read_png(mask_path, nullptr, size, &claimed);
        if (!claimed.empty() && claimed != size) {
          throw Failure{message(yaml_path, line, "mask",
                                parsed->mask_file + " is " + std::to_string(claimed.width) + "x" +
                                    std::to_string(claimed.height) + ", expected the resolution " +
                                    std::to_string(size.width) + "x" +
                                    std::to_string(size.height))};
        }
        if (cam.info.mask.type() != CV_8UC1) cam.info.mask.release();  // a mask is grey
        if (cam.info.mask.empty()) {
          throw Failure{
              message(yaml_path, line, "mask", parsed->mask_file + " is not a readable image")};
        }
      }
      const fs::path csv = folder / "data.csv";
      const auto csv_text = read_text(csv);
      if (!csv_text) throw Failure{csv.string() + ": missing (each camera lists its frames there)"};
      cam.frames = read_camera_csv(csv, *csv_text, folder / "data");
      cams.push_back(std::move(cam));
    }
    if (cams.empty()) {
      return mav0.string() + ": no camera folders (mav0/<name>/sensor.yaml with camera_model)";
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
    for (Cam& c : cams) {
      r.cameras_.push_back(std::move(c.info));
      r.frames_.push_back(std::move(c.frames));
    }

    const auto optional_text =
        [&](const char* folder) -> std::optional<std::pair<fs::path, std::string>> {
      const fs::path p = mav0 / folder / "data.csv";
      if (!fs::exists(p, ec)) return std::nullopt;
      auto t = read_text(p);
      if (!t) throw Failure{p.string() + ": cannot read"};
      return std::make_pair(p, *t);
    };
    if (auto t = optional_text(kTruthDir)) r.truth_ = read_states<TruthSample>(t->first, t->second);
    if (auto t = optional_text(kOnboardDir))
      r.onboard_ = read_states<OnboardSample>(t->first, t->second);
    if (auto t = optional_text(kPanTiltDir)) r.pantilt_ = read_pantilt(t->first, t->second);
    if (auto t = optional_text(kGpsDir)) r.gps_ = read_gps(t->first, t->second);
  } catch (const Failure& f) {
    return f.message;
  } catch (const fs::filesystem_error& e) {
    return std::string(e.what());
  }

  bool any = false;
  const auto extend = [&](std::int64_t a, std::int64_t b) {
    if (!any) r.span_ = {a, b};
    r.span_ = {std::min(r.span_.first, a), std::max(r.span_.second, b)};
    any = true;
  };
  const auto span_of = [&](const auto& v) {
    if (!v.empty()) extend(v.front().stamp_ns, v.back().stamp_ns);
  };
  span_of(r.truth_);
  span_of(r.onboard_);
  span_of(r.gps_);
  span_of(r.pantilt_);
  for (const auto& f : r.frames_) span_of(f);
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
