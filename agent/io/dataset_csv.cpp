// The dataset's CSV files (read with text::parse_csv): the row checker and the four row readers
// (states, pan-tilt, GPS, camera frames), and the shortest round-trip form of a double they are
// written in.
#include "io/dataset_csv.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string_view>

#include "text/csv.h"
#include "text/yaml_fields.h"

namespace vireo::io {

using sensor::GpsSample;
using sensor::OnboardSample;
using sensor::PanTiltSample;
using sensor::TruthSample;

std::string format_double(double v) {
  std::array<char, 32> buf;
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

namespace detail {

std::string field_message(const fs::path& file, int line, const std::string& field,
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

namespace {

const char* const kStateColumns[] = {
    "timestamp",  "p_RS_R_x",   "p_RS_R_y",   "p_RS_R_z",   "q_RS_w",    "q_RS_x",
    "q_RS_y",     "q_RS_z",     "v_RS_R_x",   "v_RS_R_y",   "v_RS_R_z",  "b_w_RS_S_x",
    "b_w_RS_S_y", "b_w_RS_S_z", "b_a_RS_S_x", "b_a_RS_S_y", "b_a_RS_S_z"};
const char* const kPanTiltColumns[] = {"timestamp", "pan", "tilt", "pan_cmd", "tilt_cmd"};
const char* const kGpsColumns[] = {"timestamp", "p_x", "p_y", "p_z", "v_x", "v_y", "v_z"};
const char* const kCameraColumns[] = {"timestamp", "filename"};

using text::CsvRow;

// A headerless CSV file (EuRoC's header is a '#' comment) with its fixed column names, or Failure.
text::CsvTable read_csv(const fs::path& file, const std::string& content,
                        const char* const* columns, std::size_t ncolumns) {
  auto t = text::parse_csv(content, file.string(), {.header = false, .comment = '#'});
  if (!t) throw Failure{t.error()};
  t->columns.names.assign(columns, columns + ncolumns);
  return std::move(*t);
}

class CsvChecker {
 public:
  CsvChecker(fs::path file, const text::CsvColumns& columns,
             std::vector<std::size_t> allowed_counts)
      : file_(std::move(file)), columns_(columns), allowed_(std::move(allowed_counts)) {}

  void check_count(const CsvRow& r) const {
    const std::size_t n = r.fields.size();
    if (std::find(allowed_.begin(), allowed_.end(), n) != allowed_.end()) return;
    std::size_t want = allowed_.back();
    for (std::size_t a : allowed_) {
      if (a > n) {
        want = a;
        break;
      }
    }
    if (n < want) {
      throw Failure{field_message(
          file_, r.line, columns_.names[n],
          "missing (row has " + std::to_string(n) + " columns, expected " + counts() + ")")};
    }
    throw Failure{field_message(file_, r.line, "",
                                "row has " + std::to_string(n) + " columns, expected " + counts())};
  }

  std::int64_t stamp(const CsvRow& r) {
    auto v = columns_.integer(r, 0, 0);
    if (!v) throw Failure{v.error()};
    if (have_prev_ && *v <= prev_) {
      throw Failure{
          field_message(file_, r.line, "timestamp",
                        r.fields[0] + " is not after the previous row's " + std::to_string(prev_))};
    }
    prev_ = *v;
    have_prev_ = true;
    return *v;
  }

  double number(const CsvRow& r, std::size_t i) const {
    auto v = columns_.number(r, i);
    if (!v) throw Failure{v.error()};
    return *v;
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
  const text::CsvColumns& columns_;
  std::vector<std::size_t> allowed_;
  std::int64_t prev_ = 0;
  bool have_prev_ = false;
};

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

}  // namespace

template <class T>
std::vector<T> read_states(const fs::path& file, const std::string& text) {
  const text::CsvTable t = read_csv(file, text, kStateColumns, 17);
  CsvChecker c(file, t.columns, {8, 11, 17});
  std::vector<T> out;
  for (const CsvRow& r : t.rows) {
    c.check_count(r);
    T s;
    s.stamp_ns = c.stamp(r);
    s.world_p_m = {c.number(r, 1), c.number(r, 2), c.number(r, 3)};
    s.world_q_body = geometry::Quat(c.number(r, 4), c.number(r, 5), c.number(r, 6), c.number(r, 7));
    const double n = s.world_q_body.norm();
    if (std::abs(n - 1) > 1e-3) {
      throw Failure{
          field_message(file, r.line, "q_RS_w",
                        "quaternion (w, x, y, z) has norm " + format_double(n) + ", expected 1")};
    }
    if (r.fields.size() >= 11) s.world_v_mps = {c.number(r, 8), c.number(r, 9), c.number(r, 10)};
    if (r.fields.size() >= 17) {
      s.gyro_bias_radps = {c.number(r, 11), c.number(r, 12), c.number(r, 13)};
      s.accel_bias_mps2 = {c.number(r, 14), c.number(r, 15), c.number(r, 16)};
    }
    out.push_back(s);
  }
  return out;
}

std::vector<PanTiltSample> read_pantilt(const fs::path& file, const std::string& text) {
  const text::CsvTable t = read_csv(file, text, kPanTiltColumns, 5);
  CsvChecker c(file, t.columns, {3, 5});
  std::vector<PanTiltSample> out;
  for (const CsvRow& r : t.rows) {
    c.check_count(r);
    PanTiltSample s;
    s.stamp_ns = c.stamp(r);
    s.pan_rad = c.number(r, 1);
    s.tilt_rad = c.number(r, 2);
    if (r.fields.size() == 5) {
      s.pan_cmd = c.number(r, 3);
      s.tilt_cmd = c.number(r, 4);
    }
    out.push_back(s);
  }
  return out;
}

std::vector<GpsSample> read_gps(const fs::path& file, const std::string& text) {
  const text::CsvTable t = read_csv(file, text, kGpsColumns, 7);
  CsvChecker c(file, t.columns, {4, 7});
  std::vector<GpsSample> out;
  for (const CsvRow& r : t.rows) {
    c.check_count(r);
    GpsSample s;
    s.stamp_ns = c.stamp(r);
    s.world_p_m = {c.number(r, 1), c.number(r, 2), c.number(r, 3)};
    if (r.fields.size() == 7) s.world_v_mps = {c.number(r, 4), c.number(r, 5), c.number(r, 6)};
    out.push_back(s);
  }
  return out;
}

std::vector<FrameRecord> read_camera_csv(const fs::path& file, const std::string& text,
                                         const fs::path& data_dir) {
  const text::CsvTable t = read_csv(file, text, kCameraColumns, 2);
  CsvChecker c(file, t.columns, {2});
  std::vector<FrameRecord> out;
  for (const CsvRow& r : t.rows) {
    c.check_count(r);
    FrameRecord f;
    f.stamp_ns = c.stamp(r);
    f.filename = r.fields[1];
    if (f.filename.empty()) throw Failure{field_message(file, r.line, "filename", "empty")};
    if (std::string why = filename_problem(f.filename); !why.empty()) {
      throw Failure{field_message(file, r.line, "filename", why)};
    }
    std::error_code ec;
    if (!fs::is_regular_file(data_dir / f.filename, ec)) {
      throw Failure{
          field_message(file, r.line, "filename", "data/" + f.filename + " does not exist")};
    }
    out.push_back(std::move(f));
  }
  return out;
}

template std::vector<TruthSample> read_states<TruthSample>(const fs::path&, const std::string&);
template std::vector<OnboardSample> read_states<OnboardSample>(const fs::path&, const std::string&);

}  // namespace detail
}  // namespace vireo::io
